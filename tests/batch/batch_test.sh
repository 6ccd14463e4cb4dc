#!/usr/bin/env bash
# `inkmat batch` (issue 16, docs/BATCH.md): a manifest of 12 small jobs run whole and sharded 3
# ways through GNU parallel, sharing a cache folder, gives the same files byte for byte; a batch killed after 5 jobs
# resumes and redoes only the other 7; a changed output is redone; a failed job is recorded and
# the batch goes on to exit 2; bad manifests exit 2 naming the JSON path.
set -euo pipefail
inkmat=$1
work=$(mktemp -d /tmp/inkmat-batch-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "batch_test: FAIL: $*" >&2; exit 1; }
cd "$work"

cat >m.json <<'JSON'
{"scene": "default", "outputs": ["svg", "png"],
 "jobs": [{"id": "stipple", "resolution": [64, 64]},
          {"id": "hatch", "resolution": [64, 64], "style": {"marks": "hatch"}, "seed": 4}],
 "generate": {"materials": ["smooth-plastic", "oak"], "views": {"turntable": 3}}}
JSON
[ "$("$inkmat" batch m.json --out a --list | wc -l)" -eq 12 ] || fail "the manifest does not expand to 12 jobs"
ids=$("$inkmat" batch m.json --out a --list)  # (not piped into grep -q: under pipefail its early exit fails the pipe)
grep -qx "hatch.oak.view-001" <<<"$ids" || fail "generated ids: $ids"

# Whole, then sharded 3 ways through GNU parallel: the same files, byte for byte.
"$inkmat" batch -q m.json --out a
[ "$(grep -c '"status":"done"' a/status.jsonl)" -eq 12 ] || fail "the whole run did not record 12 done jobs"
if command -v parallel >/dev/null; then
  # The shards share one cache folder, written by three processes at once (core/cache.h).
  parallel --will-cite "$inkmat" batch -q m.json --out b --cache-dir cache --shard {}/3 ::: 0 1 2
  [ "$(cat b/status-*-of-3.jsonl | grep -c '"status":"done"')" -eq 12 ] || fail "the shards did not record 12 done jobs"
else
  echo "batch_test: GNU parallel is absent (Debian package parallel): the shards run one after another"
  for i in 0 1 2; do "$inkmat" batch -q m.json --out b --cache-dir cache --shard "$i/3"; done
fi
for f in a/*.svg a/*.png; do cmp -s "$f" "b/$(basename "$f")" || fail "$(basename "$f") differs between the whole and the sharded run"; done
[ "$(ls b/*.svg | wc -l)" -eq 12 ] || fail "the shards wrote $(ls b/*.svg | wc -l) drawings, expected 12"
[ -n "$(find cache -name '*.inkmatcache')" ] || fail "the shards left no cache entry"
echo "batch_test: 12 jobs whole and in 3 shards through parallel (one cache folder between them): the same 24 files"

# A sweep of seeds and a style key over one view: the jobs after the first draw from its render
# (the same scene but for style and seed), and give the files that each job run alone gives.
cat >sweep.json <<'JSON'
{"scene": "default", "outputs": ["svg", "png"],
 "jobs": [{"id": "st", "resolution": [64, 64]}, {"id": "ha", "resolution": [64, 64], "style": {"marks": "hatch"}}],
 "generate": {"sweep": {"path": "seed", "values": [1, 2, 3]}}}
JSON
"$inkmat" batch -q sweep.json --out s 2>s.err
grep -q "; 5 job(s) drawn from the previous job's render" s.err || fail "the sweep did not draw 5 jobs from one render: $(cat s.err)"
for i in 0 1 2 3 4 5; do "$inkmat" batch -q sweep.json --out s1 --shard "$i/6" 2>s1.err
  grep -q "; 0 job(s) drawn from the previous" s1.err || fail "a job alone was drawn from another's render"; done
for f in s/*.svg s/*.png; do cmp -s "$f" "s1/$(basename "$f")" || fail "$(basename "$f"): drawn from the held render, it differs from the job run alone"; done
[ "$(ls s/*.svg | wc -l)" -eq 6 ] || fail "the sweep wrote $(ls s/*.svg | wc -l) drawings, expected 6"
# In 2 shards the run of 6 splits in two runs of 3, one per shard: each renders once.
for i in 0 1; do "$inkmat" batch -q sweep.json --out s2 --shard "$i/2" 2>s2.err
  grep -q "; 2 job(s) drawn from the previous" s2.err || fail "shard $i/2 did not draw 2 jobs from one render: $(cat s2.err)"; done
[ "$("$inkmat" batch sweep.json --out s2 --list --shard 1/2 | tr '\n' ' ')" = "ha.seed=1 ha.seed=2 ha.seed=3 " ] ||
  fail "shard 1/2 of the sweep: $("$inkmat" batch sweep.json --out s2 --list --shard 1/2 | tr '\n' ' ')"
for f in s/*.svg s/*.png; do cmp -s "$f" "s2/$(basename "$f")" || fail "$(basename "$f") differs in 2 shards"; done
echo "batch_test: a sweep of 6 jobs over one view: 1 render (2 in 2 shards), the same 12 files as each job alone"

# Killed after 5 jobs (as by SIGKILL: no cleanup), then resumed: 5 skipped, 7 run.
set +e
INKMAT_BATCH_ABORT_AFTER=5 "$inkmat" batch -q m.json --out c
code=$?
set -e
[ "$code" -eq 137 ] || fail "the aborted batch exited $code"
[ "$(grep -c '"status":"done"' c/status.jsonl)" -eq 5 ] || fail "the aborted batch recorded $(grep -c done c/status.jsonl) jobs"
"$inkmat" batch m.json --out c >c.log
[ "$(grep -c '"status":"skipped"' c.log)" -eq 5 ] || fail "the resumed batch skipped $(grep -c skipped c.log) jobs, expected 5"
[ "$(grep -c '"status":"done"' c.log)" -eq 7 ] || fail "the resumed batch ran $(grep -c '"done"' c.log) jobs, expected 7"
for f in a/*.svg a/*.png; do cmp -s "$f" "c/$(basename "$f")" || fail "$(basename "$f") differs after the resume"; done
# An output changed since: its job is redone, the others skipped.
echo "<!-- edited -->" >>c/hatch.oak.view-001.svg
"$inkmat" batch m.json --out c >c2.log
[ "$(grep -c '"status":"done"' c2.log)" -eq 1 ] && [ "$(grep -c '"status":"skipped"' c2.log)" -eq 11 ] ||
  fail "after one output changed: $(grep -c '"done"' c2.log) redone, $(grep -c skipped c2.log) skipped"
for f in a/*.svg; do cmp -s "$f" "c/$(basename "$f")" || fail "$(basename "$f") was not restored"; done
echo "batch_test: killed after 5 jobs, resumed: 5 skipped, 7 run; a changed output redone"

# A failing job: recorded with its JSON path, the others done, exit 2.
cat >bad-job.json <<'JSON'
{"scene": "default", "jobs": [{"id": "good", "resolution": [48, 48]},
                              {"id": "bad", "resolution": [48, 48], "material": {"preset": "brushed-metl"}},
                              {"id": "also-good", "resolution": [48, 48], "seed": 2}]}
JSON
set +e
"$inkmat" batch -q bad-job.json --out d 2>d.err
code=$?
set -e
[ "$code" -eq 2 ] || fail "a batch with a failed job exited $code, expected 2"
grep -q '"where":"material.preset"' <<<"$(grep '"id":"bad"' d/status.jsonl)" || fail "the failed job's line lacks its JSON path: $(cat d/status.jsonl)"
[ "$(grep -c '"status":"done"' d/status.jsonl)" -eq 2 ] || fail "the good jobs did not run past the failed one"
[ ! -e d/bad.svg ] || fail "the failed job left a file"
# A turntable of a camera whose eye is not three numbers: its jobs fail naming it, no crash.
echo '{"scene": "default", "jobs": [{"id": "e", "camera": {"eye": ["a", 0, 5]}}], "generate": {"views": {"turntable": 2}}}' >bad-eye.json
set +e
"$inkmat" batch -q bad-eye.json --out f 2>/dev/null
code=$?
set -e
[ "$code" -eq 2 ] || fail "a turntable of a bad eye exited $code, expected 2"
[ "$(grep -c '"where":"camera.eye' f/status.jsonl)" -eq 2 ] || fail "the bad eye is not named: $(cat f/status.jsonl)"
echo "batch_test: a failed job: recorded, the batch went on, exit 2"

# Bad manifests: exit 2, the JSON path named, nothing run.
expect_error() {
  local text=$1 expected=$2
  shift 2
  printf '%s' "$text" >bad.json
  set +e
  "$inkmat" batch bad.json --out e "$@" >/dev/null 2>bad.err
  local code=$?
  set -e
  [ "$code" -eq 2 ] || fail "manifest $text: exit $code, expected 2"
  grep -q -- "$expected" bad.err || fail "manifest $text: the message does not name '$expected': $(cat bad.err)"
}
expect_error '{"scene": "default", "jobz": []}' 'jobz'
expect_error '{"scene": "default", "jobs": [{"id": "a/b"}]}' 'jobs\[0\].id'
expect_error '{"scene": "default", "jobs": [{"id": "x"}, {"id": "x"}]}' 'two jobs have the id "x"'
expect_error '{"scene": "default", "generate": {"views": {"turntable": 0}}}' 'generate.views.turntable'
expect_error '{"scene": "default", "generate": {"sweep": {"path": "material.brdf.lobes[x].n", "values": [1]}}}' 'generate.sweep.path'
expect_error '{"scene": "default", "outputs": ["svg", "tiff"]}' 'outputs\[1\]'

expect_error '{"jobs": [{"id": "x"}]}' 'scene'
expect_error '{"scene": "default"}' '--shard' --shard 3/3
expect_error '{"scene": "nowhere.json"}' 'nowhere.json'
[ ! -e e ] || fail "a bad manifest made its output folder"
echo "batch_test: bad manifests exit 2 naming the JSON path"
echo "batch_test: ok"
