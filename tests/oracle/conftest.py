"""Prints the largest relative differences per system recorded by the oracle comparisons."""


def pytest_terminal_summary(terminalreporter):
    import sys
    common = sys.modules.get("oracle_common")
    report = getattr(common, "REPORT", None)
    if not report:
        return
    terminalreporter.section("oracle: largest relative differences (runtime vs SymPy)")
    for system in sorted({s for s, _ in report}):
        items = [(q, v) for (s, q), v in report.items() if s == system]
        terminalreporter.write_line(
            f"{system}: " + ", ".join(f"{q} {v:.2e}" for q, v in items))
