"""The command-line tools of launch_scripts (their scripts/ are entry points)."""
import sys
import traceback


def run_tool(name, main, errors=(ValueError, RuntimeError), trace=False):
    """Runs main(argv) as the tool `name`: exits with its code, or with 1 and "name: error: ..."
    on stderr for an expected error (`errors`; `trace`: also its traceback)."""
    try:
        sys.exit(main(sys.argv[1:]))
    except errors as e:
        print('%s: error: %s' % (name, e), file=sys.stderr)
        if trace:
            traceback.print_exc()
        sys.exit(1)
