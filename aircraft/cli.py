"""``harv aero build``: write a JSBSim aerodynamics file from a coefficient table."""

from __future__ import annotations

import argparse
import sys

from aircraft import aerobuild
from aircraft.errors import InputError
from aircraft.files import check_out_file, check_writable


def register(subparsers: argparse._SubParsersAction) -> None:
    aero = subparsers.add_parser("aero", help="aerodynamic tables")
    aero_sub = aero.add_subparsers(dest="aero_command", required=True, metavar="ACTION")
    build = aero_sub.add_parser(
        "build", help="write a JSBSim <aerodynamics> file from a CSV of coefficients versus alpha",
        description=aerobuild.__doc__.split("\n\n")[0])
    build.add_argument("csv", help="coefficient table (alpha_deg + the 33 columns of harv_aero_alpha.csv)")
    build.add_argument("xml", help="aerodynamics file to write, e.g. aircraft/f18harv/aero/mytables.xml; "
                                   "must not exist, unless --force")
    build.add_argument("--force", action="store_true", help="replace XML if it exists")
    build.add_argument("--kind", choices=("table", "polynomial"), default="table",
                       help="tables as given (default) or least-squares polynomials in alpha")
    build.set_defaults(func=_build)


def _build(args: argparse.Namespace) -> int:
    xml = check_out_file(args.xml, args.force, "the XML file")
    if not xml.parent.is_dir():
        raise InputError(f"{xml}: folder {xml.parent} does not exist")
    check_writable(xml.parent, xml)
    fit = aerobuild.build(args.csv, args.xml, args.kind)
    if fit is not None and fit.max_degree < aerobuild.MAX_DEGREE:
        print(f"harv aero build: warning: {args.csv}: {fit.max_degree + 1} alpha rows determine polynomials of "
              f"degree {fit.max_degree} at most (up to {aerobuild.MAX_DEGREE} with more rows)", file=sys.stderr)
    print(f"wrote {args.xml} ({args.kind})")
    if fit is not None:
        print(f"{'coefficient':12s} {'degree':>6s} {'max_err':>10s} {'rms_err':>10s}")
        for name in aerobuild.COEFFICIENTS:
            degree = len(fit.coefficients[name]) - 1
            print(f"{name:12s} {degree:6d} {fit.max_error[name]:10.3e} {fit.rms_error[name]:10.3e}")
    return 0
