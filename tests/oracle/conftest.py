"""Prints the largest relative differences per system recorded by test_generic_kanes_method.py."""


def pytest_terminal_summary(terminalreporter):
    import sys
    mb = sys.modules.get("model_bridge")
    report = getattr(mb, "REPORT", None)
    if not report:
        return
    terminalreporter.section("oracle: largest relative differences (runtime vs SymPy)")
    for system in sorted({s for s, _ in report}):
        items = [(q, v) for (s, q), v in report.items() if s == system]
        terminalreporter.write_line(
            f"{system}: " + ", ".join(f"{q} {v:.2e}" for q, v in items))
