"""A report whose run description holds markup, rendered in a real (headless) browser.

The description ``</script><img src=x onerror=alert(2)>`` once closed the
report's results block: the report's JavaScript failed and the image's
handler ran. Needs playwright and Debian's chromium-headless-shell, as
tests/test_browser.py (whose fixtures these are); where either is missing the
test is skipped, saying why, except under CI (``CI=true``), where it fails.
"""

import json
import os
import shutil

import pytest
import yaml
from conftest import snakemake

pytestmark = pytest.mark.slow

BROWSER = shutil.which("chromium-headless-shell") or "/usr/bin/chromium-headless-shell"
IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")
ATTACK = "</script><img src=x onerror=alert(2)>"


@pytest.fixture(scope="module")
def browser():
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
    page = browser.new_page()
    errors = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    yield page
    page.close()
    assert not errors, f"JavaScript errors: {errors}"


def _hostile_report(tiny_run, tmp_path):
    """A copy of the tiny run with the attack as its description, its config.yaml rebuilt, and its report."""
    run = tmp_path / "run"
    shutil.copytree(tiny_run, run, symlinks=True)
    path = run / "config/test.yaml"
    text = "".join(
        f"description: {json.dumps(ATTACK)}\n" if line.startswith("description:") else line
        for line in path.read_text().splitlines(keepends=True)
    )
    path.write_text(text)
    assert yaml.safe_load(text)["description"] == ATTACK
    snakemake(run, "results/test/config.yaml", "--cores", "1", "--configfile", "config/test.yaml")
    snakemake(run, "--configfile", "config/test.yaml", "--report", "report.html")
    return run / "report.html"


def test_a_description_with_markup_runs_nothing_and_the_report_works(tiny_run, tmp_path, page):
    report = _hostile_report(tiny_run, tmp_path)
    dialogs = []
    page.on("dialog", lambda dialog: (dialogs.append(dialog.message), dialog.dismiss()))
    page.goto(report.as_uri())
    page.get_by_text("Results", exact=True).click()
    page.get_by_text("test", exact=True).first.click()
    page.get_by_text("configuration", exact=True).first.click()
    assert "results/test/config.yaml" in page.inner_text("body")
    # The item's rule and parameters, as the report shows them: the description as its digest.
    page.locator("tr", has_text="config.yaml").locator("a[iconname=information-circle]").click()
    page.get_by_text("resolved_config", exact=True).wait_for(timeout=10_000)
    details = page.inner_text("body")
    assert "'description': {'sha256': '" in details and ATTACK not in details
    assert page.locator("img[onerror]").count() == 0
    assert dialogs == []
