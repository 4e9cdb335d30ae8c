#!/usr/bin/env python
"""Write the marked numbers and tables of README.md and docs/*.md from the published files
in tools/reference (ladfn_sumo/experiments/rendering.py says how a number is marked).

    python tools/render_docs.py            # rewrite every marked number that differs from its file
    python tools/render_docs.py --check    # only say which differ (exit 1 if any): the test runs this

Run it after tools/reference.py has remade a folder; a page's text outside the markers is
left as it is.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ladfn_sumo.errors import fail
from ladfn_sumo.experiments import rendering
from ladfn_sumo.experiments.published import ROOT


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="change nothing; list what differs, exit 1 if anything")
    parser.add_argument("pages", nargs="*", type=Path, help="the pages (default: README.md and docs/*.md)")
    args = parser.parse_args(argv)
    source, differing, errors = rendering.Source(), 0, []
    for page in args.pages or rendering.pages():
        if not page.is_file():
            fail(f"{page}: no such page")
        text = page.read_text()
        try:
            found = rendering.stale(text, source, page.resolve())
            if found and not args.check:
                page.write_text(rendering.render(text, source, page.resolve()))
        except rendering.RenderError as err:  # the other pages are still written
            errors.append(f"{page}: {err}")
            continue
        shown_page = page.resolve().relative_to(ROOT) if page.resolve().is_relative_to(ROOT) else page
        for key, shown, expected in found:
            print(f"{shown_page}: {key}: {shown.strip()[:60]!r} -> {expected.strip()[:60]!r}")
        differing += len(found)
    if errors:
        fail(errors[0] + (f" (and {len(errors) - 1} more pages)" if len(errors) > 1 else ""))
    if args.check and differing:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
