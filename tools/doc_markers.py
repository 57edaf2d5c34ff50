"""Tables written into a markdown file between two marker comments: the one writer of the scripts that keep a
table of docs/ up to date (tools/bench_all.py, research/locomotion.py and the scripts that share its arguments).

    from doc_markers import write_between_markers
    write_between_markers("docs/performance.md", "<!-- x: begin -->", "<!-- x: end -->", text, "x")
"""
import sys


def write_between_markers(doc, begin, end, text, tool):
    """Replaces what lies between the first `begin` and the `end` after it in the file `doc` by "\\n" text "\\n";
    exits naming `tool` if the file lacks either marker."""
    with open(doc) as f:
        whole = f.read()
    if begin not in whole or end not in whole:
        sys.exit(f"{tool}: {doc} lacks the markers {begin} ... {end}")
    head, rest = whole.split(begin, 1)
    _, tail = rest.split(end, 1)
    with open(doc, "w") as f:
        f.write(head + begin + "\n" + text + "\n" + end + tail)
