#!/usr/bin/env bash
# facemote preview as a user runs it: contact sheets of files and of a sweep directory's jobs,
# a video whose frames, size and rate ffprobe reads back, undrawn FAPs listed once, and bad
# requests refused (exit 2; a missing ffmpeg exit 1) without touching any file.
# Usage: preview.sh FACEMOTE_BINARY SHARED_DATA_DIR
set -euo pipefail
bin=$1
data=$2
xface="$data/xface"
source "$(dirname "${BASH_SOURCE[0]}")/common.bash"
command -v ffprobe >/dev/null || fail "ffprobe missing (scripts/setup.sh installs ffmpeg)"

is_png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{print $1*16777216+$2*65536+$3*256+$4 "x" $5*16777216+$6*65536+$7*256+$8}'; }

# Two files, three columns of 128 px: 200 + 3 x (128 + 6) wide, 30 + 2 x (128 + 6) high.
"$bin" preview "$xface/beg.fap" "$xface/joy.fap" --at 0,1,2 --size 128 -o "$tmp/files.png" \
  2>"$tmp/err" || fail "sheet of files: $(cat "$tmp/err")"
is_png "$tmp/files.png" || fail "files.png is not a PNG"
[ "$(png_size "$tmp/files.png")" = "602x298" ] || fail "files.png is $(png_size "$tmp/files.png")"
# (Only facemote's own lines count: under ASan, LeakSanitizer adds its report of suppressions.)
! grep -q '^\(preview\|facemote\):' "$tmp/err" || fail "real clips drew with a message: $(cat "$tmp/err")"
"$bin" preview "$xface/beg.fap" --every 1 --label "the original" -o "$tmp/one.svg" \
  || fail "svg sheet"
grep -q '</svg>' "$tmp/one.svg" || fail "one.svg is not finished"

# A sweep directory: jobs by number and by value, the input clip first.
"$bin" sweep "$xface/beg.fap" -o "$tmp/sweep" --preset neutral,indirect-sustained,direct-strong,free \
  --backend cpu 2>/dev/null || fail "sweep"
"$bin" preview "$tmp/sweep" --jobs 3,1 --at 0,2 --size 96 -o "$tmp/jobs.png" || fail "--jobs"
[ "$(png_size "$tmp/jobs.png")" = "404x336" ] || fail "jobs.png: $(png_size "$tmp/jobs.png")"
"$bin" preview "$tmp/sweep" --where time=-1 --at 0 --size 96 -o "$tmp/where.png" || fail "--where"
[ "$(png_size "$tmp/where.png")" = "302x234" ] || fail "where.png: $(png_size "$tmp/where.png")"
expect_exit 2 "lists no job 9 (it lists 4 jobs)" "$bin" preview "$tmp/sweep" --jobs 9 -o "$tmp/x.png"
expect_exit 2 "no job matches --where time=0.5" "$bin" preview "$tmp/sweep" --where time=0.5 \
  -o "$tmp/x.png"
expect_exit 2 "pick jobs of a sweep directory" "$bin" preview "$xface/beg.fap" --jobs 1 -o "$tmp/x.png"

# Video: frames, size and rate as asked (joy.fap: 108 frames at 25 fps; 2 cells of 128 px).
"$bin" preview "$xface/beg.fap" "$xface/joy.fap" --size 128 -o "$tmp/clip.mp4" || fail "mp4"
probe=$(ffprobe -v error -count_frames -select_streams v:0 -of csv=p=0 \
  -show_entries stream=codec_name,width,height,r_frame_rate,nb_read_frames "$tmp/clip.mp4")
[ "$probe" = "h264,256,208,25/1,108" ] || fail "clip.mp4 probes as $probe"
"$bin" preview "$tmp/sweep" --jobs 0,3 --size 64 -o "$tmp/clip.webm" || fail "webm"
probe=$(ffprobe -v error -count_frames -select_streams v:0 -of csv=p=0 \
  -show_entries stream=codec_name,width,nb_read_frames "$tmp/clip.webm")
[ "$probe" = "vp9,192,107" ] || fail "clip.webm probes as $probe"
expect_exit 2 "a video shows every frame" "$bin" preview "$xface/beg.fap" --every 1 -o "$tmp/x.mp4"
expect_exit 2 "an even cell size" "$bin" preview "$xface/beg.fap" --size 99 -o "$tmp/x.mp4"
mkdir "$tmp/nobin"
expect_exit 1 "install Debian's ffmpeg package" env PATH="$tmp/nobin" "$bin" preview \
  "$xface/beg.fap" -o "$tmp/x.mp4"

# Visemes and expressions are listed once, not silently dropped.
hl="$data/dialects/high-level-and-comments.fap"
"$bin" preview "$hl" "$hl" --at 0 -o "$tmp/hl.png" 2>"$tmp/err" || fail "high-level clip"
[ "$(grep -c '^preview:' "$tmp/err")" -eq 1 ] || fail "expected one line: $(cat "$tmp/err")"
grep -q "^preview: not drawn: FAP 1 viseme, FAP 2 expression" "$tmp/err" || fail "$(cat "$tmp/err")"

# Bad requests: exit 2, and no file is written or changed.
cp "$xface/beg.fap" "$tmp/in.fap"
before=$(cksum <"$tmp/in.fap")
expect_exit 2 "refusing to overwrite" "$bin" preview "$tmp/in.fap" -o "$tmp/in.fap"
expect_exit 2 "refusing to overwrite" "$bin" preview "$tmp/sweep" -o "$tmp/sweep/manifest.jsonl"
ln -s "$tmp/in.fap" "$tmp/link.png"
expect_exit 2 "link.png" "$bin" preview "$xface/beg.fap" -o "$tmp/link.png"
[ -L "$tmp/link.png" ] || fail "the link was replaced"
rm "$tmp/link.png"
expect_exit 2 "needs a file name" "$bin" preview "$xface/beg.fap" -o -
[ "$(cksum <"$tmp/in.fap")" = "$before" ] || fail "an input changed"
printf '{"version": 1, "points": {}}' >"$tmp/face.json"
expect_exit 2 "face.json: points: missing feature point" "$bin" preview "$tmp/in.fap" \
  --face "$tmp/face.json" -o "$tmp/x.png"
expect_exit 2 "face.json: not valid JSON" bash -c "echo '{' >'$tmp/face.json' && \
  '$bin' preview '$tmp/in.fap' --face '$tmp/face.json' -o '$tmp/x.png'"
expect_exit 2 "unknown sheet format '.jpg'" "$bin" preview "$tmp/in.fap" -o "$tmp/x.jpg"
expect_exit 2 "given 2 times for 1 rows" "$bin" preview "$tmp/in.fap" --label a --label b \
  -o "$tmp/x.png"
expect_exit 2 "after the last frame of every input" "$bin" preview "$tmp/in.fap" --at 9 \
  -o "$tmp/x.png"
expect_exit 2 "--size: expected a cell size from 32 to 1024" "$bin" preview "$tmp/in.fap" \
  --size 5000 -o "$tmp/x.png"
expect_exit 2 "nothere.fap" "$bin" preview "$tmp/nothere.fap" -o "$tmp/x.png"
printf '2.1 empty 25 0\n' >"$tmp/empty.fap"
expect_exit 2 "empty.fap: has no frames to draw" "$bin" preview "$tmp/empty.fap" -o "$tmp/x.png"
printf '2.1 slow 0.5 1\n%s\n0\n' "$(printf '0 %.0s' $(seq 68) | sed 's/ $//')" >"$tmp/slow.fap"
# The reader refuses the rate before the video's own check (which guards clips built in memory).
expect_exit 2 "slow.fap:1: expected fps as a number from 1 to 1000" "$bin" preview \
  "$tmp/slow.fap" -o "$tmp/x.mp4"
[ ! -e "$tmp/x.png" ] && [ ! -e "$tmp/x.mp4" ] && [ ! -e "$tmp/x.jpg" ] || fail "a refused preview wrote"
leftover=$(find "$tmp" -name '.*.tmp-*')
[ -z "$leftover" ] || fail "temporaries left: $leftover"
echo "preview.sh: all checks passed"
