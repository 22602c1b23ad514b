#!/usr/bin/python3
"""Fails when the committed plain-XML sources of sumo_nets/ differ from what their generators write now.

    /usr/bin/python3 sumo_nets/tools/check_sources.py

Regenerate with gen_city.py / gen_country.py --out sumo_nets/<net> after changing a generator.
"""
import filecmp
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def main():
    stale = []
    for net in ("city", "country"):
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run([sys.executable, os.path.join(HERE, "gen_%s.py" % net), "--out", tmp], check=True)
            for name in sorted(os.listdir(tmp)):
                committed = os.path.join(ROOT, net, name)
                if not os.path.exists(committed) or not filecmp.cmp(os.path.join(tmp, name), committed, shallow=False):
                    stale.append("%s/%s" % (net, name))
    if stale:
        print("out of date with their generators: %s\n(run /usr/bin/python3 sumo_nets/tools/gen_<net>.py --out "
              "sumo_nets/<net>, and commit the result)" % ", ".join(stale))
        return 1
    print("sumo_nets sources match their generators")
    return 0


if __name__ == "__main__":
    sys.exit(main())
