"""Regenerate the stability maps of docs/stability.md: run each map's study (only the points not
yet in its dataset), then redraw its figure and rewrite its table in the document, between the
markers ``<!-- map NAME -->`` and ``<!-- end map NAME -->``.

    python docs/scripts/stability_map.py                       # every map, about 25 minutes on 2 cores
    python docs/scripts/stability_map.py --only stability_cfl

The studies' folders are runs/studies/<study name>/; delete one to rerun its study from scratch.
"""
from __future__ import annotations

import argparse
import re
import shutil

from report_run import ROOT

from sphfw.study import default_study_dir, map_report, run_study

DOC = ROOT / "docs" / "stability.md"
MAPS = {"stability_cfl": "physics.timestep.cfl"}
"""Study (configs/studies/<name>.yaml) -> the axis its map is drawn along."""


def regenerate(name: str, axis: str) -> None:
    study = ROOT / "configs" / "studies" / f"{name}.yaml"
    outdir = ROOT / default_study_dir(study)
    run_study(study, outdir)
    figure, table = map_report(outdir, axis)
    shutil.copyfile(figure, ROOT / "docs" / "figures" / f"{name}.png")
    splice(name, table.read_text(encoding="utf-8"))
    print(f"{name}: docs/figures/{name}.png and its table in {DOC.relative_to(ROOT)}")


def splice(name: str, table: str) -> None:
    """Put ``table`` between the document's markers of map ``name``."""
    text = DOC.read_text(encoding="utf-8")
    pattern = re.compile(rf"(<!-- map {name} -->\n).*?(<!-- end map {name} -->)", re.DOTALL)
    if not pattern.search(text):
        raise SystemExit(f"{DOC}: no markers <!-- map {name} --> ... <!-- end map {name} -->")
    DOC.write_text(pattern.sub(lambda match: match.group(1) + table + match.group(2), text), encoding="utf-8")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=sorted(MAPS), action="append", help="regenerate this map only")
    for name in parser.parse_args().only or MAPS:
        regenerate(name, MAPS[name])


if __name__ == "__main__":
    main()
