"""The HTML checklist, opened in a real (headless) Chromium as an operator would open it.

Two drivers: Chromium's own --dump-dom/--screenshot for what the browser parsed, and Playwright
(launched on Debian's chromium, no browser download) to tick boxes, type initials, reload and
print. The parity test (every item of checklist.md is in checklist.html) needs no browser.
"""
from __future__ import annotations

import json
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml

from fcp.algorithms.gyro_simulator import FlexibleMode

from tests.conftest import AC0600, REPO, pass_tm

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(CHROMIUM is None, reason="headless Chromium not installed (.ci/run installs it)")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
CASES = yaml.safe_load((REPO / "tests" / "dry_run_cases.yaml").read_text())


def _chromium(tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    profile = tmp_path / "chromium-profile"
    return subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", *args],
                          capture_output=True, text=True, timeout=120, check=False)


@pytest.mark.slow
@needs_chromium
def test_checklist_renders_in_chromium(invoke, tmp_path):
    assert invoke("dry-run", AC0600, "--param", "mode=out_of_plane", "--out", tmp_path / "run").exit_code == 0
    page = (tmp_path / "run" / "checklist.html").resolve()
    dom = _chromium(tmp_path, "--dump-dom", page.as_uri())
    assert dom.returncode == 0, dom.stderr
    html = dom.stdout
    # the browser parsed the whole document: banner, every step with its tick box, the stack hash
    assert 'id="dry-run-banner"' in html and "DRY RUN - NOT FOR UPLINK" in html
    assert html.count('type="checkbox" name="') == 23
    assert 'id="step-RWA_A.set_cmd_ang_mom"' in html and "ZAC20035 RWA_A.set_cmd_ang_mom" in html
    stack_hash = json.loads((tmp_path / "run" / "tc_stack.json").read_text())["sha256"]
    assert stack_hash in html
    assert '<img src="plots/dft.png"' in html
    # the script ran: progress counted, nothing ticked yet so no completion banner
    assert '<span id="progress">0 of 26 ticked, 0 of 1 Go/No-Go answered GO</span>' in html
    assert 'id="all-ticked" role="status" hidden=""' in html
    shot = tmp_path / "checklist.png"
    result = _chromium(tmp_path, f"--screenshot={shot}", "--window-size=1200,2400", page.as_uri())
    assert result.returncode == 0, result.stderr
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 20_000


@pytest.mark.slow
@needs_chromium
def test_stopped_checklist_shows_the_stop_in_chromium(invoke, tmp_path):
    result = invoke("dry-run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--out", tmp_path / "run")
    assert result.exit_code == 3
    dom = _chromium(tmp_path, "--dump-dom", (tmp_path / "run" / "checklist.html").resolve().as_uri())
    assert dom.returncode == 0, dom.stderr
    assert 'id="stopped"' in dom.stdout and "one_offloading_cycle" in dom.stdout
    assert "NONE — no TC stack was produced" in dom.stdout


# --- every item of checklist.md is in checklist.html -------------------------------------------

class _Text(HTMLParser):
    """The text a reader sees (script, style and title left out), whitespace collapsed."""

    def __init__(self):
        super().__init__()
        self.parts: list[str] = []
        self.skip = 0

    def handle_starttag(self, tag, attrs):
        self.skip += tag in ("script", "style", "title")

    def handle_endtag(self, tag):
        self.skip -= tag in ("script", "style", "title")

    def handle_data(self, data):
        if not self.skip:
            self.parts.append(data)


def _html_text(html: str) -> str:
    parser = _Text()
    parser.feed(html)
    return " ".join("".join(parser.parts).split())


def _markdown_items(md: str) -> list[str]:
    """Every item of the Markdown checklist as plain text: table cells, headings, list items.

    A list item is cut at its ' — ' separators (the HTML lays some parts out in their own block);
    Markdown markup, tick boxes '[ ]' and the blanks '____' to fill in by hand are left out.
    """
    def plain(text: str) -> str:
        text = re.sub(r"!\[([^\]]*)\]\([^)]*\)", r"\1", text)
        text = text.replace("**", "").replace("`", "").replace("_(", "(").replace(")_", ")").replace("[ ]", "")
        return " ".join(re.sub(r"_{3,}", "", text).split())

    items = []
    for line in md.splitlines():
        line = line.strip()
        if not line or re.fullmatch(r"\|?[-| ]+\|?", line) or line.startswith("```"):  # rules and code fences are markup
            continue
        if line.startswith("|"):
            items.extend(plain(cell) for cell in line.strip("|").split("|") if plain(cell))
            continue
        line = re.sub(r"^(#+ |> |- \[ \] |- )", "", line)
        items.extend(plain(part) for part in line.split(" — ") if plain(part))
    return items


def _assert_parity(folder: Path) -> int:
    md = (folder / "checklist.md").read_text()
    text = _html_text((folder / "checklist.html").read_text())
    items = _markdown_items(md)
    missing = [item for item in items if item not in text]
    assert not missing, f"in checklist.md but not in checklist.html: {missing[:10]}"
    return len(items)


@pytest.mark.slow
@pytest.mark.parametrize("procedure_id,case", [(p, c) for p in sorted(CASES) for c in CASES[p]])
def test_html_checklist_carries_every_item_of_the_markdown_one(invoke, tmp_path, procedure_id, case):
    params = [a for k, v in CASES[procedure_id][case].items() for a in ("--param", f"{k}={v}")]
    procedure = next((REPO / "procedures").glob(f"*/{procedure_id}.yaml"))
    assert invoke("dry-run", procedure, *params, "--out", tmp_path / "run").exit_code == 0
    assert _assert_parity(tmp_path / "run") > 20


@pytest.mark.slow
def test_html_checklist_parity_when_stopped_warned_and_waived(invoke, approve, tmp_path):
    approve(AC0600)
    stopped = invoke("dry-run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--out", tmp_path / "stopped")
    assert stopped.exit_code == 3
    _assert_parity(tmp_path / "stopped")
    waived = invoke("run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0",
                    "--tm", pass_tm(tmp_path / "pass.csv", "torsion", (3.0, -3.0, 0.0)),
                    "--waive", "one_offloading_cycle", "--reason", "two cycles accepted by the flight director",
                    "--operator", "SPACON-1", "--out", tmp_path / "waived")
    assert waived.exit_code == 0, waived.output
    _assert_parity(tmp_path / "waived")
    html = (tmp_path / "waived" / "checklist.html").read_text()
    assert "one_offloading_cycle</code> waived by SPACON-1: two cycles accepted by the flight director" in html
    # a 1st out-of-plane mode at 0.25 Hz, above the predicted 0.17-0.22 Hz: a warning
    modes = [FlexibleMode(0.25, 7.5e-3, 2e-4), FlexibleMode(0.47, 2.8e-3, 5e-5)]
    tm = pass_tm(tmp_path / "warn.csv", "out_of_plane", (0.82, 0.0, -0.82), modes=modes)
    warned = invoke("run", AC0600, "--param", "mode=out_of_plane", "--tm", tm, "--out", tmp_path / "warned")
    assert warned.exit_code == 0, warned.output
    assert "## Warnings" in (tmp_path / "warned" / "checklist.md").read_text()
    _assert_parity(tmp_path / "warned")


@pytest.mark.slow
def test_parity_check_sees_a_missing_item(invoke, tmp_path):
    """The parity check itself: an HTML checklist without the author row fails it."""
    assert invoke("dry-run", AC0600, "--param", "mode=out_of_plane", "--out", tmp_path / "run").exit_code == 0
    page = tmp_path / "run" / "checklist.html"
    page.write_text(page.read_text().replace("<tr><th>Author</th><td>fcp flight dynamics team</td></tr>", ""))
    with pytest.raises(AssertionError, match="fcp flight dynamics team"):
        _assert_parity(tmp_path / "run")


@pytest.mark.slow
def test_md_and_html_show_the_contingency_with_title_and_trigger(invoke, tmp_path):
    assert invoke("dry-run", AC0600, "--param", "mode=out_of_plane", "--out", tmp_path / "run").exit_code == 0
    crp = ("CRP-AC0601** WOL not entered or not exited (representative CRP identifier) — when AOCMS_PHASE does "
           "not reach WOLP, or does not return to GSEP, within the timeouts")
    md = (tmp_path / "run" / "checklist.md").read_text()
    assert md.count("  - Contingency: **" + crp) == 3  # WOL_MGR.switch_on (its verifier), wol_entered, wol_exited
    text = _html_text((tmp_path / "run" / "checklist.html").read_text())
    assert text.count("Contingency: " + crp.replace("**", "")) == 3


# --- ticks and initials persist in the browser (Playwright on Debian's chromium) ---------------

@pytest.fixture
def browser_profile(tmp_path):
    """Launch Chromium with a persistent profile: returns a function opening a fresh context on it."""
    sync_api = pytest.importorskip("playwright.sync_api", reason="playwright not installed (pip install -e '.[test]')")
    if CHROMIUM is None:
        pytest.skip("headless Chromium not installed (.ci/run installs it)")
    manager = sync_api.sync_playwright().start()
    contexts = []

    def open_context():
        # generous timeouts: the test machine may be loaded (these are bounds, not timing assertions)
        context = manager.chromium.launch_persistent_context(
            str(tmp_path / "profile"), executable_path=CHROMIUM, headless=True, timeout=180_000,
            args=["--no-sandbox", "--disable-gpu"], viewport={"width": 1100, "height": 1400})
        context.set_default_timeout(120_000)
        contexts.append(context)
        return context

    yield open_context
    for context in contexts:
        context.close()  # closing twice is harmless
    manager.stop()


def _dry_run(invoke, folder: Path, mode: str = "out_of_plane") -> str:
    assert invoke("dry-run", AC0600, "--param", f"mode={mode}", "--out", folder).exit_code == 0
    return (folder / "checklist.html").resolve().as_uri()


@pytest.mark.slow
def test_ticks_and_initials_survive_a_reload_and_a_browser_restart(invoke, tmp_path, browser_profile):
    url = _dry_run(invoke, tmp_path / "run")
    context = browser_profile()
    page = context.new_page()
    page.goto(url)
    page.check('[data-key="step:dh"]')
    page.check('[data-key="precondition:2"]')
    page.fill('[data-key="initials:dh"]', "JD")
    page.check('[data-key="decision:WOL_MGR.switch_on"][value="no-go"]')
    page.fill('[data-key="flight-director:WOL_MGR.switch_on"]', "M. Warhaut")
    page.reload()
    assert page.is_checked('[data-key="step:dh"]') and page.is_checked('[data-key="precondition:2"]')
    assert not page.is_checked('[data-key="step:participation"]')
    assert page.input_value('[data-key="initials:dh"]') == "JD"
    assert page.is_checked('[data-key="decision:WOL_MGR.switch_on"][value="no-go"]')
    assert page.input_value('[data-key="flight-director:WOL_MGR.switch_on"]') == "M. Warhaut"
    assert page.text_content("#progress") == "2 of 26 ticked, 0 of 1 Go/No-Go answered GO"
    key = page.get_attribute("body", "data-storage-key")
    stack_hash = json.loads((tmp_path / "run" / "tc_stack.json").read_text())["sha256"]
    assert key == f"fcp-checklist/dry-run/stack/{stack_hash}"
    saved = json.loads(page.evaluate("key => localStorage.getItem(key)", key))
    assert saved == {"step:dh": True, "precondition:2": True, "initials:dh": "JD",
                     "decision:WOL_MGR.switch_on": "no-go", "flight-director:WOL_MGR.switch_on": "M. Warhaut"}
    context.close()
    page = browser_profile().new_page()  # the browser closed and opened again on the same profile
    page.goto(url)
    assert page.is_checked('[data-key="step:dh"]') and page.input_value('[data-key="initials:dh"]') == "JD"


@pytest.mark.slow
def test_ticks_are_kept_per_stack(invoke, tmp_path, browser_profile):
    """Every checklist opened from file:// shares one storage: the stack hash keeps them apart."""
    first = _dry_run(invoke, tmp_path / "out_of_plane")
    second = _dry_run(invoke, tmp_path / "in_plane", mode="in_plane")
    stopped = invoke("dry-run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--out", tmp_path / "stopped")
    assert stopped.exit_code == 3
    page = browser_profile().new_page()
    page.goto(first)
    page.check('[data-key="step:dh"]')
    page.goto(second)
    assert not page.is_checked('[data-key="step:dh"]')
    page.goto((tmp_path / "stopped" / "checklist.html").resolve().as_uri())
    assert not page.is_checked('[data-key="step:dh"]')
    key = page.get_attribute("body", "data-storage-key")
    assert re.fullmatch(r"fcp-checklist/dry-run/stopped/[0-9a-f]{64}", key)
    page.check('[data-key="step:dh"]')
    page.goto(first)
    assert page.is_checked('[data-key="step:dh"]')


@pytest.mark.slow
def test_banner_shows_when_every_box_is_ticked_and_clear_resets(invoke, tmp_path, browser_profile):
    url = _dry_run(invoke, tmp_path / "run")
    page = browser_profile().new_page()
    page.goto(url)
    banner = page.locator("#all-ticked")
    boxes = page.locator('input[type="checkbox"][data-key]')
    assert boxes.count() == 26  # 3 preconditions and 23 steps
    for i in range(boxes.count()):
        boxes.nth(i).check()
    assert not banner.is_visible()  # the Go/No-Go of step 11 is still open
    page.check('[data-key="decision:WOL_MGR.switch_on"][value="go"]')
    assert banner.is_visible()
    assert banner.text_content() == "Every item ticked and every Go/No-Go answered GO."
    page.uncheck('[data-key="step:freq"]')
    assert not banner.is_visible()
    page.check('[data-key="step:freq"]')
    page.reload()
    assert banner.is_visible()  # restored complete
    shot = tmp_path / "all-ticked.png"
    page.screenshot(path=str(shot), full_page=False)
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 20_000
    page.once("dialog", lambda dialog: dialog.dismiss())
    page.click("#clear-ticks")
    assert banner.is_visible()  # clearing asks first; dismissed, nothing changed
    page.once("dialog", lambda dialog: dialog.accept())
    page.click("#clear-ticks")
    assert not banner.is_visible() and page.text_content("#progress") == "0 of 26 ticked, 0 of 1 Go/No-Go answered GO"
    page.reload()
    assert not page.is_checked('[data-key="step:freq"]')


@pytest.mark.slow
def test_checklist_prints_on_a4_without_splitting_steps(invoke, tmp_path, browser_profile):
    url = _dry_run(invoke, tmp_path / "run")
    page = browser_profile().new_page()
    page.goto(url)
    page.emulate_media(media="print")
    styles = page.evaluate("""() => ({
        steps: [...document.querySelectorAll('section.step')].map(s => getComputedStyle(s).breakInside),
        rows: [...document.querySelectorAll('tr')].map(r => getComputedStyle(r).breakInside),
        toolbar: getComputedStyle(document.querySelector('.toolbar')).display})""")
    assert set(styles["steps"]) == {"avoid"} and len(styles["steps"]) == 23
    assert set(styles["rows"]) == {"avoid"} and styles["toolbar"] == "none"
    pdf = page.pdf(prefer_css_page_size=True)
    pages = re.findall(rb"/Type\s*/Page\b(?!s)", pdf)
    assert len(pages) >= 3
    # @page size A4: 210 x 297 mm is 595.28 x 841.89 pt
    boxes = {tuple(round(float(v)) for v in m) for m in re.findall(rb"/MediaBox\s*\[\s*0 0 ([\d.]+) ([\d.]+)\s*\]", pdf)}
    assert boxes == {(595, 842)}


@pytest.mark.slow
def test_every_printed_page_names_the_procedure_the_banner_and_the_stack(invoke, approve, tmp_path):
    """The @page margin boxes (repeated on every printed page) for a dry run, a run and a stopped run."""
    approve(AC0600)
    def boxes(folder: Path) -> dict:
        css = (folder / "checklist.html").read_text()
        return dict(re.findall(r"@(top-left|top-center|top-right|bottom-left) \{[^}]*content: (\"[^\"]*\")", css))

    assert invoke("dry-run", AC0600, "--param", "mode=out_of_plane", "--out", tmp_path / "dry").exit_code == 0
    stack = json.loads((tmp_path / "dry" / "tc_stack.json").read_text())["sha256"]
    procedure = json.loads((tmp_path / "dry" / "report.json").read_text())["procedure"]["sha256"]
    assert boxes(tmp_path / "dry") == {"top-left": '"FCP-AC0600 issue 1.0"', "top-center": '"DRY RUN - NOT FOR UPLINK"',
                                       "top-right": f'"TC stack {stack[:16]}..."',
                                       "bottom-left": f'"Procedure SHA-256 {procedure[:16]}..."'}
    dry_stopped = invoke("dry-run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--out", tmp_path / "dry-stopped")
    assert dry_stopped.exit_code == 3
    assert boxes(tmp_path / "dry-stopped")["top-center"] == '"DRY RUN - STOPPED - NO TC STACK"'
    tm = pass_tm(tmp_path / "pass.csv", "torsion", (3.0, -3.0, 0.0))
    stopped = invoke("run", AC0600, "--param", "mode=torsion", "--param", "delta_h_sc=0,3,0", "--tm", tm, "--out", tmp_path / "stopped")
    assert stopped.exit_code == 3
    assert boxes(tmp_path / "stopped")["top-center"] == '"STOPPED - NO TC STACK - DO NOT UPLINK"'
    assert boxes(tmp_path / "stopped")["top-right"] == '"TC stack NONE"'
    tm = pass_tm(tmp_path / "pass2.csv", "in_plane", (0.0, 0.82, 0.82))
    assert invoke("run", AC0600, "--param", "mode=in_plane", "--tm", tm, "--out", tmp_path / "run").exit_code == 0
    assert boxes(tmp_path / "run")["top-center"] == '""'
