#!/usr/bin/env bash
# python_test.sh CASE SRC BUILD ...: the Python package as a user gets it.
#   venv PYTHON      a fresh virtual environment (--system-site-packages:
#                    Debian's NumPy) gets `pip install --no-build-isolation`
#                    of a copy of python/, offline; the README's "From
#                    Python" lines then run in it, as written, from SRC
#   install PYTHON PYDIR  the package cmake --install put in
#                    BUILD/install-test/prefix/PYDIR (install_layout) imports
#                    with no TAXIS_LIBRARY and finds the library and the
#                    command of that prefix, and steps a scene
#   notebook JUPYTER examples/taxis.ipynb executed (jupyter nbconvert
#                    --execute); its runs go into BUILD/python-notebook
set -euo pipefail
case_=${1:?case}; src=$(cd "${2:?src}" && pwd); build=$(cd "${3:?build}" && pwd)
work=$build/python-$case_
rm -rf "$work"
mkdir -p "$work"
case $case_ in
venv)
  py=${4:?python}
  # a copy: pip builds in the folder it installs from
  mkdir "$work/src"
  cp -r "$src/python/pyproject.toml" "$src/python/README.md" "$src/python/taxis" "$work/src/"
  "$py" -m venv --system-site-packages "$work/venv"
  "$work/venv/bin/pip" install --no-build-isolation --no-index --no-cache-dir --quiet "$work/src"
  # the README's block: from its venv line to the first line after it that
  # holds EOF alone, the venv's folder replaced by ours
  awk '/^## From Python/ {on = 1} on && /^    \.venv\/bin\/python - <</ {grab = 1}
       grab {sub(/^    /, ""); print} grab && /^EOF$/ {exit}' "$src/README.md" \
    | sed "s#^\.venv/bin/python#$work/venv/bin/python#" > "$work/readme.sh"
  grep -q '^import taxis' "$work/readme.sh" || { echo "FAIL: no From Python block in README.md"; exit 1; }
  cd "$src"
  "$work/venv/bin/python" -c "import taxis, sys; assert taxis.__file__.startswith('$work/venv/'), taxis.__file__"
  bash -e "$work/readme.sh"
  echo "ok: pip install into a fresh venv, the README's lines run"
  ;;
install)
  py=${4:?python}; pydir=${5:?python dir}
  prefix=$build/install-test/prefix
  [ -f "$prefix/$pydir/taxis/__init__.py" ] || { echo "FAIL: no $prefix/$pydir/taxis"; exit 1; }
  [ -f "$prefix/$pydir/taxis/_installed.py" ] || { echo "FAIL: no _installed.py"; exit 1; }
  cd "$work"
  env -u TAXIS_LIBRARY -u TAXIS_COMMAND PYTHONPATH="$prefix/$pydir" "$py" - "$prefix" <<'PY'
import os, sys
import taxis
prefix = sys.argv[1]
assert taxis.__file__.startswith(prefix), taxis.__file__
assert os.path.realpath(taxis.library_path).startswith(os.path.realpath(prefix)), taxis.library_path
assert taxis.command_path() == os.path.join(prefix, "bin", "taxis"), taxis.command_path()
sim = taxis.Sim(taxis.Scene(set={"agents.count": 100, "signal.patches": 10}))
sim.step(3)
assert sim.steps == 3 and sim.positions.shape == (100, 2)
print("ok: the installed package finds", taxis.library_path)
PY
  ;;
notebook)
  jupyter=${4:?jupyter}
  TAXIS_EXAMPLE_OUT=$work/out "$jupyter" nbconvert --to notebook --execute \
    --ExecutePreprocessor.timeout=600 --output-dir "$work" "$src/examples/taxis.ipynb"
  # every code cell ran, without an error output
  "${TAXIS_PYTHON:-python3}" - "$work/taxis.ipynb" <<'PY'
import json, sys
nb = json.load(open(sys.argv[1]))
cells = [c for c in nb["cells"] if c["cell_type"] == "code"]
assert cells and all(c.get("execution_count") for c in cells), "a cell did not run"
assert not any(o.get("output_type") == "error" for c in cells for o in c.get("outputs", []))
images = sum("image/png" in o.get("data", {}) for c in cells for o in c.get("outputs", []))
assert images >= 3, f"{images} figures"
print(f"ok: {len(cells)} cells ran, {images} figures")
PY
  ;;
*) echo "python_test.sh: unknown case $case_"; exit 2 ;;
esac
