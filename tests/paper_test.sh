#!/usr/bin/env bash
# paper_test.sh SRC TAXIS: scenes/paper/reproduce.sh --quick runs every
# command of the full script and writes every table and figure the paper's
# README shows: the tables name their runs and hold a row each, the PDFs
# hold their panel labels as text, the sweep has its 25 runs.
set -u
src=${1:?usage: paper_test.sh SRC TAXIS}; taxis=${2:?usage: paper_test.sh SRC TAXIS}
t=$(mktemp -d "${TMPDIR:-/tmp}/taxis-paper.XXXXXX")
trap 'rm -rf "$t"' EXIT
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }
TAXIS=$taxis bash "$src/scenes/paper/reproduce.sh" --quick "$t/p" 2> "$t/log.txt"
rc=$?
check "[ $rc -eq 0 ]" "reproduce.sh --quick exits 0 ($(tail -n 3 "$t/log.txt"))"
o=$t/p
check "[ \$(grep -c '^runs/' '$o/tables/1-scheme.txt') -eq 6 ]" "table 1: the 4 scheme/resolution runs and 2 gradient runs"
check "grep -q '^runs/def_h0.12_s1  groups 10:' '$o/tables/2-hmin.txt' && grep -q '^runs/def_h0.12_diff ' '$o/tables/2-hmin.txt'" "table 2: h_min = 0.12, and the difference gradient"
check "[ \$(grep -c '^[0-9]' '$o/tables/3-fig2.txt') -eq 11 ]" "table 3: Fig. 2's spread at 11 dumps"
check "[ \$(grep -c '^== ' '$o/tables/4-fig5.txt') -eq 6 ] && grep -q ' ari' '$o/tables/4-fig5.txt'" "table 4: Fig. 5's six runs with the ARI"
check "[ \$(grep -c '^== ' '$o/tables/6-deposit.txt') -eq 7 ]" "table 6: the seven deposit/kernel/dt runs"
for f in fig3-abc-123.pdf fig2.pdf fig5.pdf; do
  check "pdftotext '$o/figures/$f' - | grep -q '(a) *step'" "figures/$f: panels labelled, as text"
done
# the paper's labels (taxis figure --labels)
check "pdftotext '$o/figures/fig3-def-456.pdf' - | grep -q '(d) *step' && pdftotext '$o/figures/fig3-def-456.pdf' - | grep -q '(6) *step'" "figures/fig3-def-456.pdf: labelled d-f, 4-6"
check "pdftotext '$o/figures/fig5.pdf' - | grep -q '(1) *step'" "figures/fig5.pdf: labelled a-d, 1-4"
for f in fig3-def-456.png fig5.png; do
  check "[ -s '$o/figures/$f' ]" "figures/$f"
done
check "[ \$(tail -n +2 '$o/sweep-da/results.csv' | wc -l) -eq 25 ] && [ -s '$o/sweep-da/sweep.png' ]" "the sweep: 25 runs and its figure"
exit $fail
