"""Open Snakemake's HTML report in headless Chromium and check it as a reader would.

    python scripts/check_report.py REPORT.html [--build-dir DIR] [--output-dir results]
        [--chromium /usr/bin/chromium] [--screenshots DIR]

Run it with an interpreter that has Playwright for Python (``.ci/run report``
makes one from ``requirements/ci/report.txt``); Playwright drives the
system's Chromium and downloads no browser. The report is a single-page
application with its results embedded: the page's ``categories`` maps each
category and subcategory to result paths, and ``results`` maps each path to
its caption, type and data. The check walks the menu as a reader clicks it,
category by category and subcategory by subcategory, and for every row of
every result table

- clicks the eye button: a figure must load and decode in the page (a
  non-empty natural size, equal to the PNG file's when ``--build-dir`` is
  given), a PDF must fill a frame, and anything else (the metrics table) is
  a download that must give the file's bytes;
- clicks the information button: the result's caption must be in the
  sidebar.

It fails when a result of the page's data is never reached that way, a
caption is empty or not shown, the report's PNG figures are not exactly the
PNG files under ``DIR/<output dir>/figures``, the page logs a console error or an
uncaught exception, or it requests anything from outside (it must work
offline; the browser's own PDF viewer is not the page). Console warnings are
printed, not failed on. It prints one line per result and a summary, and
exits 0 when all is well, 1 otherwise.
"""

from __future__ import annotations

import argparse
import html
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from playwright.sync_api import Page, Request, sync_playwright

# As root Chromium needs --no-sandbox; the rest keep it from connecting
# anywhere in the background, which a machine without network refuses.
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
TIMEOUT_MS = 30_000
# what the page may load: itself, its embedded data, and the browser's own
# pages (its PDF viewer)
INTERNAL = ("data", "blob", "about", "chrome", "chrome-extension")
ROWS = "table tbody tr"


@dataclass
class Findings:
    """What the browser showed, and what went wrong."""

    shown: dict[str, str] = field(default_factory=dict)
    problems: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def plain(text: str) -> str:
    """Return ``text`` without HTML tags and entities, whitespace collapsed.

    Parameters
    ----------
    text : str
        An HTML fragment, such as a caption of the report.

    Returns
    -------
    str
        The text a reader sees, on one line.
    """
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", text)).split())


def png_size(path: Path) -> tuple[int, int]:
    """Return the width and height in the header of the PNG file ``path``."""
    head = path.read_bytes()[:24]
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def open_report(page: Page, url: str) -> None:
    """Load the report, wait until its application has drawn the menu.

    Also indexes the embedded data by data URI (``byUri``), so that what the
    page shows can be traced back to a result.
    """
    page.goto(url, wait_until="load")
    page.locator("#loading-screen").wait_for(state="hidden")
    page.get_by_role("link", name="Workflow", exact=True).wait_for()
    page.evaluate(
        """() => {
            window.byUri = new Map(Object.entries(results).map(([p, r]) => [r.data_uri, p]));
        }"""
    )


def open_table(page: Page, url: str, category: str, subcategory: str, single: bool) -> None:
    """Load the report and click through its menu to one subcategory's table."""
    open_report(page, url)
    page.get_by_role("link", name=category, exact=True).click()
    if not single:  # a category of one subcategory opens its table at once
        page.get_by_role("link", name=subcategory, exact=True).click()
    page.locator(ROWS).first.wait_for()


def view_row(page: Page, row: int, build: Path | None, shots: Path | None) -> tuple[str, str]:
    """Click the eye button of one row.

    Parameters
    ----------
    page : Page
        The report, showing a result table.
    row : int
        The row, from 0.
    build : Path or None
        The folder the report was made in, to compare figure sizes with.
    shots : Path or None
        A folder for a screenshot of each figure shown.

    Returns
    -------
    path : str
        The result that the button showed.
    seen : str
        What was seen, for the log.

    Raises
    ------
    AssertionError
        If nothing that is a result was shown, or a figure did not load.
    """
    eye = page.locator(ROWS).nth(row).locator("a[iconname='eye']")
    if eye.get_attribute("download") is not None:
        with page.expect_download() as download:
            eye.click()
        data = Path(download.value.path()).read_bytes()
        path = page.evaluate("uri => byUri.get(uri) ?? null", eye.get_attribute("href"))
        if path is None or not data:
            raise AssertionError(f"row {row}: the download is empty or no result")
        if build is not None and (build / path).is_file() and data != (build / path).read_bytes():
            raise AssertionError(f"{path}: the download differs from the file")
        return path, f"downloaded, {len(data)} bytes"
    eye.click()
    path = page.wait_for_function(
        """() => {
            for (const element of document.querySelectorAll("img, iframe")) {
                const path = byUri.get(element.getAttribute("src"));
                if (path !== undefined) return path;
            }
            return null;
        }"""
    ).json_value()
    tag, width, height = page.evaluate(
        """async (path) => {
            const uri = results[path].data_uri;
            const element = [...document.querySelectorAll("img, iframe")]
                .find(e => e.getAttribute("src") === uri);
            if (element.tagName !== "IMG") return [element.tagName, 0, 0];
            await element.decode();
            return [element.tagName, element.naturalWidth, element.naturalHeight];
        }""",
        path,
    )
    if tag != "IMG":
        return path, f"shown in {tag.lower()}"
    if not (width > 0 and height > 0):
        raise AssertionError(f"{path}: the figure did not load ({width} x {height})")
    if (
        build is not None
        and (build / path).is_file()
        and png_size(build / path) != (width, height)
    ):
        expected = "{} x {}".format(*png_size(build / path))
        raise AssertionError(f"{path}: shown {width} x {height} px, the file is {expected}")
    if shots is not None:
        page.screenshot(path=str(shots / path.replace("/", "_")))
    return path, f"{width} x {height} px"


def caption_shown(page: Page, row: int, path: str, caption: str) -> bool:
    """Click the information button of one row; say whether ``caption`` is shown."""
    page.locator(ROWS).nth(row).locator("a[iconname='information-circle']").click()
    page.get_by_text(path, exact=True).first.wait_for()  # the sidebar names its result
    # spaces aside: a tag of the caption (a literal's <tt>) is a space in plain() but
    # none on screen, where "<tt>n40</tt>:" reads "n40:"
    shown = "".join(plain(page.locator("body").inner_text()).split())
    return "".join(caption.split()) in shown


def check(
    report: Path,
    build: Path | None,
    chromium: str,
    shots: Path | None,
    output_dir: str = "results",
) -> Findings:
    """Open ``report`` in Chromium, walk every result, and collect the findings.

    Parameters
    ----------
    report : Path
        The HTML file ``snakemake --report`` wrote.
    build : Path or None
        The folder Snakemake ran in: its ``<output_dir>/figures/**/*.png`` must
        be exactly the report's figures, at the same sizes. None skips this.
    chromium : str
        The browser's executable.
    shots : Path or None
        A folder for one screenshot per figure, or None.
    output_dir : str
        The build's output folder under ``build`` (its config's ``output_dir``).

    Returns
    -------
    Findings
        What was shown for each result, the problems, the console warnings.
    """
    found = Findings()
    url = report.resolve().as_uri()

    def request(request: Request) -> None:
        if request.url != url and request.url.split(":", 1)[0] not in INTERNAL:
            found.problems.append(f"the page requested {request.url[:120]}")

    def console(message: Any) -> None:
        line = f"console {message.type}: {message.text}"
        if message.type == "error":
            found.problems.append(line)
        elif message.type == "warning" and line not in found.warnings:
            found.warnings.append(line)

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium, args=FLAGS)
        page = browser.new_page(viewport={"width": 1600, "height": 1000}, accept_downloads=True)
        page.set_default_timeout(TIMEOUT_MS)
        page.on("console", console)
        page.on("pageerror", lambda error: found.problems.append(f"uncaught exception: {error}"))
        page.on("request", request)

        try:
            open_report(page, url)
        except Exception as error:  # noqa: BLE001 - the one problem, with the console's
            found.problems.append(f"the report did not load: {str(error).splitlines()[0]}")
            browser.close()
            return found
        results: dict[str, Any] = page.evaluate("() => results")
        categories: dict[str, dict[str, list[str]]] = page.evaluate("() => categories")
        for category, subcategories in categories.items():
            single = len(subcategories) == 1
            for subcategory, paths in subcategories.items():
                where = f"{category} / {subcategory}"
                open_table(page, url, category, subcategory, single)
                rows = page.locator(ROWS).count()
                if rows != len(paths):
                    found.problems.append(f"{where}: {rows} table rows, {len(paths)} results")
                for row in range(rows):
                    try:
                        path, seen = view_row(page, row, build, shots)
                        caption = plain(results[path].get("caption") or "")
                        if not caption:
                            found.problems.append(f"{path}: no caption")
                            seen += ", no caption"
                        elif not caption_shown(page, row, path, caption):
                            found.problems.append(f"{path}: its caption is not shown")
                            seen += ", caption not shown"
                        else:
                            seen += ", caption shown"
                        found.shown[path] = f"{where}: {seen}"
                    except Exception as error:  # noqa: BLE001 - reported; the walk goes on
                        found.problems.append(f"{where}, row {row + 1}: {error}")
                    open_table(page, url, category, subcategory, single)
        browser.close()

    for path in sorted(results.keys() - found.shown.keys()):
        found.problems.append(f"{path}: in the report's data, never shown by its menu")
    if build is not None:
        made = {str(p.relative_to(build)) for p in (build / output_dir / "figures").rglob("*.png")}
        reported = {p for p, r in results.items() if r["mime_type"] == "image/png"}
        for path in sorted(made - reported):
            found.problems.append(f"{path}: a figure of the build, not in the report")
        for path in sorted(reported - made):
            found.problems.append(f"{path}: in the report, not a figure of the build")
    return found


def main(argv: list[str] | None = None) -> int:
    """Run the check; return the exit status (0 all well, 1 a problem)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("report", type=Path)
    parser.add_argument("--build-dir", type=Path, help="the folder Snakemake ran in")
    parser.add_argument("--output-dir", default="results", help="the build's output_dir")
    parser.add_argument("--chromium", default="/usr/bin/chromium")
    parser.add_argument("--screenshots", type=Path, help="folder for a screenshot per figure")
    args = parser.parse_args(argv)
    if args.screenshots is not None:
        args.screenshots.mkdir(parents=True, exist_ok=True)
    found = check(args.report, args.build_dir, args.chromium, args.screenshots, args.output_dir)
    found.problems = list(dict.fromkeys(found.problems))  # each reload repeats the page's
    for path, seen in sorted(found.shown.items()):
        print(f"check_report: {path}: {seen}")
    for warning in found.warnings:
        print(f"check_report: (a warning, not failed on) {warning}")
    for problem in found.problems:
        print(f"check_report: FAIL {problem}", file=sys.stderr)
    figures = sum(1 for p in found.shown if p.endswith(".png"))
    print(
        f"check_report: {len(found.shown)} results shown ({figures} figures loaded), "
        f"{len(found.problems)} problems",
        file=sys.stderr if found.problems else sys.stdout,
    )
    return 1 if found.problems else 0


if __name__ == "__main__":
    sys.exit(main())
