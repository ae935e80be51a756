//! CSV output. Every table the crate writes as CSV goes through [`CsvTable`], so that a field
//! holding a comma, a quote or a line break (a sweep point's label such as
//! `alpha=0.5,trace_decay=0.9`, a dimension's name) is quoted as RFC 4180 says and the
//! table keeps its columns.

/// A CSV table built in memory.
pub(crate) struct CsvTable {
    writer: csv::Writer<Vec<u8>>,
}

impl CsvTable {
    /// A table with the header row `header`.
    pub(crate) fn new<I, F>(header: I) -> Self
    where
        I: IntoIterator<Item = F>,
        F: AsRef<[u8]>,
    {
        let mut table = Self { writer: csv::Writer::from_writer(Vec::new()) };
        table.row(header);
        table
    }

    /// Append one row.
    pub(crate) fn row<I, F>(&mut self, fields: I)
    where
        I: IntoIterator<Item = F>,
        F: AsRef<[u8]>,
    {
        // Writing to memory cannot fail; a row of another length than the header is a bug.
        let written = self.writer.write_record(fields);
        debug_assert!(written.is_ok(), "a CSV row of another length than its header: {written:?}");
    }

    /// The table's text.
    pub(crate) fn finish(self) -> String {
        // Flushing into memory cannot fail.
        let bytes = self.writer.into_inner().ok().unwrap_or_default();
        String::from_utf8_lossy(&bytes).into_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::CsvTable;

    #[test]
    fn fields_with_commas_quotes_and_line_breaks_are_quoted() {
        let mut table = CsvTable::new(["case", "runs"]);
        table.row([r#"alpha=0.5,grid=[{"points":[1,2]}]"#, "10"]);
        table.row(["plain", "3"]);
        table.row(["two\nlines", "4"]);
        let text = table.finish();
        assert_eq!(text, "case,runs\n\"alpha=0.5,grid=[{\"\"points\"\":[1,2]}]\",10\nplain,3\n\"two\nlines\",4\n");
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let rows: Vec<csv::StringRecord> = reader.records().collect::<Result<_, _>>().unwrap();
        assert_eq!(rows.len(), 3);
        assert!(rows.iter().all(|r| r.len() == 2));
        assert_eq!(&rows[0][0], r#"alpha=0.5,grid=[{"points":[1,2]}]"#);
    }
}
