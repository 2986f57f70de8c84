"""The system tier: the pipeline against real outside systems (SLURM, the CF checker, a browser, a tmpfs).

Each is skipped, saying why, where its system is missing, but not under CI
(``CI=true``): there a skip means a broken setup, and it fails instead.
"""

import os
import shutil

import pytest

IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")
#: Debian's chromium-headless-shell, which playwright (the test extra) drives; .ci/run installs it.
BROWSER = shutil.which("chromium-headless-shell") or "/usr/bin/chromium-headless-shell"


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    report = yield
    if IN_CI and report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[-1] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome = "failed"
        report.longrepr = f"skipped under CI=true, where every system test must run: {reason}"
    return report


@pytest.fixture(scope="module")
def browser():
    """A headless Chromium driven by playwright; skipped, saying why (failed under CI), without either."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError as error:
        if IN_CI:
            raise
        pytest.skip(f"playwright is not installed ({error})")
    if not os.path.exists(BROWSER):
        if IN_CI:
            pytest.fail(f"{BROWSER} is missing: .ci/run installs Debian's chromium-headless-shell")
        pytest.skip(f"no headless browser: {BROWSER} (apt-get install chromium-headless-shell)")
    with sync_playwright() as playwright:
        # --no-sandbox: Chromium's sandbox refuses to run as root, as CI does.
        browser = playwright.chromium.launch(executable_path=BROWSER, args=["--no-sandbox"])
        yield browser
        browser.close()


@pytest.fixture
def page(browser):
    """A new page of the browser; the test fails if the page raised a JavaScript error."""
    page = browser.new_page()
    errors = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    yield page
    page.close()
    assert not errors, f"JavaScript errors: {errors}"
