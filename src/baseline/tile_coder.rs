use std::collections::HashMap;
use std::hash::BuildHasherDefault;

/// A hasher with fixed keys: the index table's order of first sight decides every index, and
/// no per-process key enters a result.
type FixedHasher = BuildHasherDefault<std::collections::hash_map::DefaultHasher>;

/// Tile coding as Sutton's `tiles3`: `tilings` offset grids over the scaled state, each tile of
/// each tiling (with the action) one binary feature, indexed by order of first sight in a
/// table of `memory` entries; past that, by a fixed hash modulo `memory` (and counted).
///
/// The state is scaled so that a tile is one unit wide (`x * tiles / (hi - lo)`); tiling `t`
/// is displaced by `t (1, 3, 5, …) / tilings` tile widths, the asymmetric offsets of
/// Miller and Glanz that `tiles3` uses.
///
/// # Examples
/// ```
/// use hfriq::baseline::TileCoder;
/// let mut coder = TileCoder::new(8, vec![(-1.2, 0.6), (-0.07, 0.07)], vec![8, 8], 4096);
/// let mut features = Vec::new();
/// coder.features(&[-0.5, 0.0], 0, &mut features);
/// assert_eq!(features, (0..8).collect::<Vec<_>>(), "eight new tiles, one per tiling");
/// coder.features(&[-0.5, 0.0], 0, &mut features);
/// assert_eq!(features, (0..8).collect::<Vec<_>>(), "the same state, the same tiles");
/// coder.features(&[-0.5, 0.0], 1, &mut features);
/// assert_eq!(features[0], 8, "another action, other tiles");
/// ```
#[derive(Debug, Clone)]
pub struct TileCoder {
    tilings: usize,
    /// `(lo, tiles / (hi - lo))` per state dimension.
    scales: Vec<(f64, f64)>,
    memory: usize,
    table: HashMap<Box<[i64]>, usize, FixedHasher>,
    collisions: u64,
    /// `floor(x * tilings)` of each scaled coordinate (scratch).
    quantised: Vec<i64>,
    /// One tile's coordinates (scratch).
    coords: Vec<i64>,
}

impl TileCoder {
    /// A coder of `tilings` tilings with `tiles[k]` tiles over `bounds[k]` in state dimension
    /// `k`, indexing at most `memory` features.
    pub fn new(tilings: usize, bounds: Vec<(f64, f64)>, tiles: Vec<usize>, memory: usize) -> Self {
        let scales = bounds.iter().zip(&tiles).map(|(&(lo, hi), &n)| (lo, n as f64 / (hi - lo))).collect();
        Self {
            tilings,
            scales,
            memory,
            table: HashMap::default(),
            collisions: 0,
            quantised: Vec::with_capacity(bounds.len()),
            coords: Vec::with_capacity(bounds.len() + 2),
        }
    }

    /// The feature indices (one per tiling, each below `memory`) of `state` and `action`,
    /// into `out`.
    pub fn features(&mut self, state: &[f64], action: usize, out: &mut Vec<usize>) {
        out.clear();
        let n = self.tilings as f64;
        self.quantised.clear();
        self.quantised
            .extend(self.scales.iter().zip(state).map(|(&(lo, scale), &x)| ((x - lo) * scale * n).floor() as i64));
        let tilings = self.tilings as i64;
        for tiling in 0..tilings {
            self.coords.clear();
            self.coords.push(tiling);
            let mut offset = tiling;
            for &q in &self.quantised {
                self.coords.push((q + offset).div_euclid(tilings));
                offset += 2 * tiling;
            }
            self.coords.push(action as i64);
            out.push(self.index());
        }
    }

    /// The index of the tile in `coords`: its place in the table, or, when the table is full,
    /// its hash.
    fn index(&mut self) -> usize {
        if let Some(&i) = self.table.get(self.coords.as_slice()) {
            return i;
        }
        if self.table.len() < self.memory {
            let i = self.table.len();
            self.table.insert(self.coords.clone().into_boxed_slice(), i);
            return i;
        }
        self.collisions += 1;
        (fnv1a(&self.coords) % self.memory as u64) as usize
    }

    /// The features in use (tiles seen, at most `memory`).
    pub fn features_used(&self) -> usize {
        self.table.len()
    }

    /// The tiles that found the table full and share an index by hash.
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// The size of the weight vector the indices address.
    pub fn memory(&self) -> usize {
        self.memory
    }
}

/// FNV-1a over the coordinates' bytes: stable across platforms and versions.
fn fnv1a(coords: &[i64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for c in coords {
        for b in c.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbouring_states_share_most_tiles_and_far_ones_none() {
        let mut coder = TileCoder::new(8, vec![(0.0, 1.0)], vec![10], 1 << 12);
        let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
        coder.features(&[0.50], 0, &mut a);
        coder.features(&[0.51], 0, &mut b);
        coder.features(&[0.90], 0, &mut c);
        let shared = |x: &[usize], y: &[usize]| x.iter().zip(y).filter(|(p, q)| p == q).count();
        // A tenth of a tile apart: all but about one tiling in eight agree.
        assert!(shared(&a, &b) >= 6, "{a:?} {b:?}");
        assert_eq!(shared(&a, &c), 0);
    }

    #[test]
    fn a_full_table_hashes_into_its_memory_and_counts_it() {
        let mut coder = TileCoder::new(4, vec![(0.0, 1.0)], vec![100], 6);
        let mut out = Vec::new();
        for i in 0..50 {
            coder.features(&[f64::from(i) / 50.0], 0, &mut out);
            assert!(out.iter().all(|&k| k < 6));
        }
        assert_eq!(coder.features_used(), 6);
        assert!(coder.collisions() > 0);
    }

    #[test]
    fn tiles3s_offsets_displace_tiling_t_by_t_over_tilings_per_dimension_step() {
        // Two dimensions, two tilings, unit tiles: tiling 1 is displaced by (1, 3) / 2 tiles,
        // so the points (0.4, 0.4) and (0.6, 0.4) share tiling 0's tile but not tiling 1's.
        let mut coder = TileCoder::new(2, vec![(0.0, 1.0), (0.0, 1.0)], vec![1, 1], 64);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        coder.features(&[0.4, 0.4], 0, &mut a);
        coder.features(&[0.6, 0.4], 0, &mut b);
        assert_eq!(a[0], b[0]);
        assert_ne!(a[1], b[1]);
    }
}
