"""The progress of a run: a bar in place on a terminal, a line every 10 % elsewhere."""
import io

from orchestration.progress import progress


class _Tty(io.StringIO):
    def isatty(self):
        return True


def _feed(show, n=1000):
    for k in range(1, n + 1):
        show(k / n)


def test_a_pipe_gets_a_line_every_ten_percent():
    s = io.StringIO()
    _feed(progress("run", s))
    lines = s.getvalue().splitlines()
    assert "\r" not in s.getvalue()
    assert [int(x.split(":")[1].split("%")[0]) for x in lines] == list(range(10, 101, 10))
    assert all(x.startswith("run: ") for x in lines)


def test_a_terminal_gets_the_bar_redrawn_in_place():
    s = _Tty()
    _feed(progress("run", s))
    text = s.getvalue()
    assert text.count("\r") == 101 and "100%" in text.split("\r")[-1]     # 0 ... 100 %
    assert text.count("\n") == 1
