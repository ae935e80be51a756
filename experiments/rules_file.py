"""Writing expert files for the experiment scripts: whole or not at all."""
import os


def write_atomically(path, text):
    """Write `text` to `path` through a temporary file renamed over it, so that a reader never
    sees half a file."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def write_base(path, header, lines):
    """Write an expert file: the `header` lines as comments, then the rule `lines`."""
    write_atomically(path, "".join(f"# {h}\n" for h in header) + "\n".join(lines) + "\n")
