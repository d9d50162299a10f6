"""Command line: ``python -m fsd run CONFIG.yaml [--out PATH] [--resume]``, ``python -m fsd cost WORKFLOW.yaml``."""

from __future__ import annotations

import argparse
import sys


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="fsd", description="Fast Stokesian dynamics of squirmers.")
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run one simulation from a YAML configuration")
    r.add_argument("config", help="run configuration (YAML)")
    r.add_argument("--out", help="trajectory path (default results/runs/<config name>.nc)")
    r.add_argument("--resume", action="store_true", help="continue an interrupted run")
    r.add_argument("--force", action="store_true", help="discard earlier output of this run")
    r.add_argument("--threads", type=int, default=None, help="numba/FFT threads")
    bar = r.add_mutually_exclusive_group()
    bar.add_argument("--progress", dest="progress", action="store_true", default=None)
    bar.add_argument("--no-progress", dest="progress", action="store_false")
    c = sub.add_parser("check", help="validate a configuration and print it in full")
    c.add_argument("config")
    k = sub.add_parser("cost", help="expected CPU hours of a workflow configuration (YAML)")
    k.add_argument("config", help="workflow configuration, e.g. config/paper.yaml")
    k.add_argument("--cores", type=int, default=2, help="cores of the machine (default 2)")
    return ap


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    from .runs.config import ConfigError, dump_config, load_config
    from .runs.driver import RunError, run

    if args.command == "cost":
        from .cost import cost_report
        from .workflow_config import WorkflowConfigError, load_workflow_config

        try:
            print(cost_report(load_workflow_config(args.config), cores=args.cores))
        except WorkflowConfigError as err:
            print(f"fsd: {err}", file=sys.stderr)
            return 2
        return 0
    try:
        if args.command == "check":
            print(dump_config(load_config(args.config)), end="")
            return 0
        path = run(
            args.config,
            args.out,
            resume=args.resume,
            force=args.force,
            threads=args.threads,
            progress=args.progress,
        )
    except ConfigError as err:
        print(f"fsd: {err}", file=sys.stderr)
        return 2
    except FileExistsError as err:
        print(f"fsd: {err}", file=sys.stderr)
        return 2
    except RunError as err:
        print(f"fsd: {err}", file=sys.stderr)
        return 3
    print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
