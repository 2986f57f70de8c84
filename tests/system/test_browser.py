"""The report and the comparison page, rendered in a real (headless) browser.

The browser is that of tests/system/conftest.py.
"""

import math

from runs import TINY_REPORT

FIGURES = (
    "fig1_schematic",
    "fig2_dynamics",
    "fig3_velocity_temperature",
    "fig3_residuals",
    "fig4_boundary_conditions",
    "fig4_residuals",
    "forces",
    "wall_friction_mu_of_I",
    "phase_durations",
    "sliding_velocity",
    "local_exponents",
    "limits_law",
)
CONSTANTS = ("α", "β", "c1", "c2", "k")


def test_comparison_page_shows_every_constant_beside_the_paper(tiny_run, page):
    page.goto((tiny_run / "results/test/comparison.html").as_uri())
    assert page.title() == "Comparison with the paper"
    # The whole comparison: the headline table first, then every convention and the goodness of fit.
    tables = page.locator("table")
    assert tables.count() >= 3
    for heading in ("Every convention", "Goodness of fit"):
        assert page.get_by_role("heading", name=heading).count() == 1, heading
    headline = tables.first
    header = headline.locator("th").all_inner_texts()
    assert header[:3] == ["constant", "paper", "ours (primary)"]
    rows = [row.locator("td").all_inner_texts() for row in headline.locator("tr").all()[1:]]
    assert [row[0] for row in rows] == list(CONSTANTS)
    assert all(len(row) == len(header) for row in rows)
    # The paper's values as the paper rounds them, beside finite numbers of ours.
    assert {row[0]: row[1] for row in rows} == {"α": "0.28", "β": "1.5", "c1": "0.51", "c2": "1.8", "k": "0.2"}
    assert all(math.isfinite(float(row[2])) for row in rows)


def _open_category(page, report, category):
    page.goto(report.as_uri())
    page.get_by_text("Results", exact=True).click()
    page.get_by_text(category, exact=True).first.click()


def test_report_has_the_description_the_tables_and_every_figure(tiny_run, page):
    report = tiny_run / TINY_REPORT

    page.goto(report.as_uri())
    assert "event-driven, no time step" in page.inner_text("body")  # report/workflow.rst

    _open_category(page, report, "test")
    body = page.inner_text("body")
    for subcategory in (
        "comparison with the paper",
        "configuration",
        "figures",
        "figures (PDF)",
        "limits",
        "limits (PDF)",
    ):
        assert subcategory in body, subcategory

    listed = {}
    for subcategory in ("figures", "figures (PDF)", "limits", "limits (PDF)"):
        _open_category(page, report, "test")
        page.get_by_text(subcategory, exact=True).first.click()
        listed[subcategory] = page.locator("td").all_inner_texts()
    items = {name for names in listed.values() for name in names}
    for figure in FIGURES:
        for extension in ("png", "pdf"):
            assert f"results/test/figures/{figure}.{extension}" in items, (figure, extension)

    # A figure opens as an image embedded in the report.
    _open_category(page, report, "test")
    page.get_by_text("figures", exact=True).first.click()
    page.locator("tr", has_text="fig3_velocity_temperature.png").locator("a[iconname=eye]").click()
    image = page.locator("img[src^='data:image/png']")
    image.first.wait_for(timeout=10_000)
    assert image.first.evaluate("img => img.naturalWidth") > 100

    # The comparison table and the resolved configuration are items of the report.
    _open_category(page, report, "test")
    page.get_by_text("comparison with the paper", exact=True).first.click()
    assert "results/test/comparison.html" in page.inner_text("body")
    _open_category(page, report, "test")
    page.get_by_text("configuration", exact=True).first.click()
    assert "results/test/config.yaml" in page.inner_text("body")
