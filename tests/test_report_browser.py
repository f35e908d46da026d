"""The standalone report.html of the quick profile in a real browser: headless Chromium
(Debian's chromium and chromium-driver, installed by bin/chromium-local if missing, skipped
where they cannot be) through selenium. Every image loads, the page does not scroll
sideways at 1400 px, the summary table has one row per claim, every internal link lands."""
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from granular1d.report import claims

ROOT = Path(__file__).resolve().parents[1]
WIDTH = 1400
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         f"--window-size={WIDTH},1000"]


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.service import Service

    out = subprocess.run([sys.executable, ROOT / "bin/chromium-local"], capture_output=True,
                         text=True, timeout=900)
    if out.returncode == 3:
        pytest.skip(f"no headless Chromium on this machine: {out.stderr.strip()}")
    assert out.returncode == 0, out.stderr
    chromium, chromedriver = out.stdout.split()
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for flag in FLAGS + [f"--user-data-dir={tmp_path_factory.mktemp('chromium')}"]:
        options.add_argument(flag)
    driver = webdriver.Chrome(options=options, service=Service(executable_path=chromedriver))
    yield driver
    driver.quit()


@pytest.mark.pipeline
def test_the_quick_report_renders_in_a_browser(results, browser):
    page = results / "report/report.html"
    artifacts = yaml.safe_load((ROOT / "workflow/artifacts.yaml").read_text())
    n_claims = len(claims.load(ROOT / "config/paper.yaml", ROOT / "workflow/tables.yaml",
                               sections=set(artifacts)))
    browser.get(page.as_uri())
    run = browser.execute_script
    assert run("return document.readyState") == "complete"
    images = run("return Array.from(document.images).map(i => [i.alt, i.complete, "
                 "i.naturalWidth])")
    assert len(images) >= 8
    assert all(done and width > 0 for _, done, width in images), images
    assert run("return document.documentElement.scrollWidth") <= WIDTH
    assert run("return document.querySelectorAll('#summary tbody tr').length") == n_claims
    broken = run("return Array.from(document.querySelectorAll('a[href^=\"#\"]'))"
                 ".map(a => a.getAttribute('href').slice(1))"
                 ".filter(id => !document.getElementById(id))")
    assert broken == []
    assert run("return document.querySelectorAll('a[href^=\"#\"]').length") >= n_claims
