#!/usr/bin/env bash
# View-factor benchmark: cluttered rooms from `radiosity scene room`, one
# surface per polygon, closure enforced; time, surfaces, rays, row-sum error
# before enforcement, and the largest deviation from a high-sample reference
# (--rays 256 --eps 1e-5) where one is computed. Prints a Markdown table.
#
#   bench/viewfactors.sh [BUILD_DIR] [BOXES...]      (default: build 0 5 10)
set -euo pipefail
build=${1:-build}
shift || true
boxes=("$@")
[ ${#boxes[@]} -gt 0 ] || boxes=(0 5 10)
bin="$build/bin/radiosity"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Floor, ceiling and walls must face into the room: flip them when the
# generator's floor faces down.
inward() {
    python3 - "$1" "$2" <<'PY'
import sys
lines = open(sys.argv[1]).read().split('\n')
verts = [tuple(map(float, l.split()[1:4])) for l in lines if l.startswith('v ')]
mat, floor = None, None
for l in lines:
    if l.startswith('usemtl'): mat = l.split()[1]
    if l.startswith('f ') and mat == 'floor':
        floor = [int(t.split('/')[0]) for t in l.split()[1:]]
        break
a, b, c = (verts[i - 1] for i in floor[:3])
u = [b[k] - a[k] for k in range(3)]
v = [c[k] - a[k] for k in range(3)]
flip = u[2] * v[0] - u[0] * v[2] < 0
out, mat = [], None
for l in lines:
    if l.startswith('usemtl'): mat = l.split()[1]
    if flip and l.startswith('f ') and mat in ('floor', 'wall'):
        w = l.split()
        l = 'f ' + ' '.join(reversed(w[1:]))
    out.append(l)
open(sys.argv[2], 'w').write('\n'.join(out))
PY
}

report() {  # json key
    python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['report'][sys.argv[2]])" "$1" "$2"
}

max_dev() {  # a.json b.json
    python3 - "$1" "$2" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))['F']
b = json.load(open(sys.argv[2]))['F']
print('%.2e' % max(abs(x - y) for ra, rb in zip(a, b) for x, y in zip(ra, rb)))
PY
}

echo "| boxes | surfaces | threads | seconds | rays | queries without rays | max row-sum error before | pairs above eps | max abs dev. from reference |"
echo "|---|---|---|---|---|---|---|---|---|"
for n in "${boxes[@]}"; do
    "$bin" scene room --boxes "$n" --seed 1 -o "$work/room$n.obj" > /dev/null
    inward "$work/room$n.obj" "$work/in$n.obj"
    cp "$work/room$n.mtl" "$work/in$n.mtl" 2> /dev/null || true
    sed -i "s/mtllib room$n.mtl/mtllib in$n.mtl/" "$work/in$n.obj"
    dev="—"
    if [ "$n" -le 5 ]; then
        "$bin" viewfactors "$work/in$n.obj" -o "$work/ref$n.json" --surfaces polygon \
            --enforce none --rays 256 --eps 1e-5 --max-depth 12 -q
    fi
    for t in 1 2; do
        "$bin" viewfactors "$work/in$n.obj" -o "$work/f$n.json" --surfaces polygon \
            --enforce none --threads "$t" -q
        j="$work/f$n.json"
        surfaces=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['surfaces']))" "$j")
        [ -f "$work/ref$n.json" ] && dev=$(max_dev "$j" "$work/ref$n.json")
        printf "| %s | %s | %s | %.2f | %s | %s of %s | %.2e | %s | %s |\n" "$n" "$surfaces" "$t" \
            "$(report "$j" seconds)" "$(report "$j" rays)" "$(report "$j" decided_without_rays)" \
            "$(report "$j" oracle_queries)" "$(report "$j" max_row_sum_error_before)" \
            "$(report "$j" pairs_above_eps)" "$dev"
    done
done
