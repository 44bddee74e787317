"""The progress bar draws on a terminal only, and its figures are the work done."""

import io

from seamirror.progress import Progress


class Tty(io.StringIO):
    def isatty(self):
        return True


def test_silent_in_a_pipe_and_when_quiet():
    pipe = io.StringIO()
    with Progress(5, stream=pipe) as bar:
        for _ in range(5):
            bar.advance()
    assert pipe.getvalue() == ""
    tty = Tty()
    with Progress(5, stream=tty, quiet=True) as bar:
        bar.advance(5)
    assert tty.getvalue() == ""


def test_terminal_line_counts_rate_and_eta():
    tty = Tty()
    bar = Progress(10, "frames", "render", stream=tty)
    bar.done = 4
    line = bar.line(2.0)  # 4 in 2 s: 2/s, 6 left: 3 s
    assert "4/10 frames" in line and "2.00/s" in line and "ETA     3 s" in line
    assert line.startswith("render [" + "#" * 11 + ".")
    bar.advance(6)
    bar.close()
    out = tty.getvalue()
    assert out.startswith("\r") and "10/10 frames" in out and out.endswith("ETA     0 s\n")
