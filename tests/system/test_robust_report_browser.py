"""A report whose run description holds markup, rendered in a real (headless) browser.

The description ``</script><img src=x onerror=alert(2)>`` once closed the
report's results block: the report's JavaScript failed and the image's
handler ran. The browser is that of tests/system/conftest.py.
"""

from runs import ATTACK, TINY_REPORT


def test_a_description_with_markup_runs_nothing_and_the_report_works(hostile_report_run, page):
    report = hostile_report_run / TINY_REPORT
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
