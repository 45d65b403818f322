"""Writes one `## ` section of a Markdown file (docs/benchmarks.md) in place: the section that
starts with `heading` is replaced up to the next `## ` heading, or appended when there is none."""

import pathlib


def write_section(path, heading: str, section: str):
    path = pathlib.Path(path)
    text = path.read_text() if path.exists() else "# Benchmarks\n\n"
    start = text.find(heading)
    if start >= 0:
        end = text.find("\n## ", start + 1)
        text = text[:start] + section + (text[end + 1 :] if end >= 0 else "")
    else:
        text = text.rstrip("\n") + "\n\n" + section
    path.write_text(text)
