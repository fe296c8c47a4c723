#!/usr/bin/env python3
"""The rooms of vsdm, the dependencies between them, and the picture.

  python3 docs/architecture.py            # rewrites docs/architecture.svg
  python3 docs/architecture.py --check    # exits 1 on a dependency against the layers,
                                          # a cycle between rooms, or a stale picture

A room is a folder of sources (kernel/exact, mapping/volume, ...). The room
graph comes from the #include lines of the sources themselves, so the
picture cannot drift from the code: --check (a ctest) fails when it does.
Only the Python standard library is used.
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIBRARIES = ('kernel', 'io', 'mapping')   # the layers below the tool
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)

# What each room holds, for the picture (one line each).
ROOMS = {
    'cli': 'the vsdm tool: options, reports, commands',
    'python': 'the Python module vsdm (numpy arrays)',
    'io/common': 'text scanning, round-trip doubles, atomic files, SHA-256, zlib, XML',
    'io/mesh': 'tet meshes: MEDIT, VTK, VTU, Gmsh, TetGen',
    'io/surface': 'triangle surfaces: OFF, OBJ, STL',
    'io/json': 'reports, target descriptions',
    'io/image': 'label images (INR, NIfTI, Analyze, MGH)',
    'io/organ': 'segmentation repairs, Mesh_3, phantom',
    'mapping': 'the seeded RNG',
    'mapping/target': 'sphere, ellipsoid, mesh targets; v5 placement',
    'mapping/surface': 'mSDM m1-m4 (v1, v5)',
    'mapping/volume': 'v2/v6 relax, v3/v7 correct, v4/v8 preserve',
    'mapping/metrics': 'Table 1: r_angle, r_vol, e_d',
    'mapping/certificate': 'what "certified" means',
    'mapping/pipeline': 'v1-v8 end to end',
    'kernel/mesh': 'mesh model, topology, validation',
    'kernel/exact': 'exact predicates, census',
    'kernel/link': 'star-shapedness, kernel regions, exact LP',
    'kernel/repair': 'vertex order, chords, structure repairs',
    'kernel/generate': 'Kuhn cube meshes (tests, bench)',
    'kernel/parallel': 'thread pool, ordered sums',
}


# The top layer holds the interfaces: the tool (cli/) and the Python module
# (python/), which converts arrays and reports what the tool reports.
INTERFACES = ('cli', 'python')


def room_of(path):
    parts = path.split('/')
    if parts[0] in INTERFACES:
        return parts[0]
    if parts[0] in LIBRARIES:
        return parts[0] if len(parts) == 2 else parts[0] + '/' + parts[1]
    return None


def layer_of(room):
    top = room.split('/')[0]
    return 'cli' if top in INTERFACES else top


def scan():
    """room -> {room it includes: [(file, header), ...]}"""
    graph = {}
    for top in INTERFACES + LIBRARIES:
        for folder, _, files in os.walk(os.path.join(ROOT, top)):
            for name in sorted(files):
                if not name.endswith(('.h', '.cpp', '.in')):
                    continue
                path = os.path.relpath(os.path.join(folder, name), ROOT).replace(os.sep, '/')
                src = room_of(path)
                if src is None:
                    continue
                graph.setdefault(src, {})
                with open(os.path.join(ROOT, path), encoding='utf-8') as f:
                    for header in INCLUDE.findall(f.read()):
                        dst = room_of(header)
                        if dst and dst != src:
                            graph[src].setdefault(dst, []).append((path, header))
    return graph


def violations(graph):
    """Dependencies that break the layers: kernel uses nothing of vsdm; io and
    mapping use the kernel only (never each other); nothing below uses the
    interfaces (cli/, python/)."""
    allowed = {'kernel': {'kernel'}, 'io': {'kernel', 'io'}, 'mapping': {'kernel', 'mapping'},
               'cli': {'kernel', 'io', 'mapping', 'cli'}}
    bad = []
    for src, deps in graph.items():
        for dst, where in deps.items():
            if layer_of(dst) not in allowed[layer_of(src)]:
                bad += ['%s includes %s (%s may not use %s)' % (f, h, layer_of(src), layer_of(dst)) for f, h in where]
    return bad


def cycles(graph):
    """Cycles between rooms of one layer (the rooms of a layer form a DAG)."""
    found, state = [], {}

    def visit(room, stack):
        state[room] = 1
        for dst in sorted(graph.get(room, {})):
            if layer_of(dst) != layer_of(room):
                continue
            if state.get(dst) == 1:
                found.append(' -> '.join(stack[stack.index(dst):] + [dst]))
            elif state.get(dst) is None:
                visit(dst, stack + [dst])
        state[room] = 2

    for room in sorted(graph):
        if state.get(room) is None:
            visit(room, [room])
    return found


def levels(graph, rooms):
    """Height of each room inside its layer: 0 for rooms using no other room of the layer."""
    memo = {}

    def h(room):
        if room not in memo:
            memo[room] = 0
            deps = [d for d in graph.get(room, {}) if layer_of(d) == layer_of(room)]
            memo[room] = 1 + max(h(d) for d in deps) if deps else 0
        return memo[room]

    return {r: h(r) for r in rooms}


# ------------------------------------------------------------------ the SVG

COLOURS = {'kernel': '#dbe8f5', 'io': '#e6f2dc', 'mapping': '#fbe9d0', 'cli': '#eeeeee'}
EDGE = {'kernel': '#3b6ea5', 'io': '#4f8a3a', 'mapping': '#c07a16', 'cli': '#666666'}

# The data flow of `vsdm map`: (step, rooms it runs in, text).
FLOW = [
    ('read', ['cli', 'io/mesh', 'io/json'], 'read the model (any format) and the target description'),
    ('check', ['kernel/mesh', 'kernel/exact', 'kernel/repair'], 'validate; exact census: every tet positive; count chords'),
    ('align', ['mapping/pipeline'], 'similarity transform into the outer target'),
    ('v1', ['mapping/surface', 'mapping/target'], 'mSDM of the OMS onto the OTS (m1, m2, m4)'),
    ('v2', ['mapping/volume'], 'relax the other vertices (harmonic solve)'),
    ('v3', ['mapping/volume', 'kernel/link'], 'Correction method 1, then 2 along the OTS'),
    ('v4', ['mapping/volume', 'mapping/metrics'], 'angle- and volume-preserving map, Eqs. (7)-(10)'),
    ('v5', ['mapping/target', 'mapping/surface'], 'place each LT (PCA), mSDM of each IMS onto its ITS'),
    ('v6', ['mapping/volume'], 'relax the inner vertices'),
    ('v7', ['mapping/volume', 'kernel/link'], 'Correction methods 1 and 2 (IMS along ITS)'),
    ('v8', ['mapping/volume', 'mapping/metrics'], 'preserving map, OMS and IMS fixed; Table 1'),
    ('write', ['io/mesh', 'io/common'], 'write shortest round-trip doubles, atomically'),
    ('certify', ['io/mesh', 'mapping/certificate', 'kernel/exact'], 'read the file back; certify what was written'),
    ('report', ['io/json', 'cli'], 'JSON report: stages, censuses, Table 1, certificate'),
]


def esc(s):
    return s.replace('&', '&amp;').replace('<', '&lt;').replace('>', '&gt;').replace('"', '&quot;')


def svg(graph):
    rooms = sorted(ROOMS)
    lv = levels(graph, rooms)
    box_w, box_h, gap_x, gap_y = 212, 46, 16, 30
    pos = {}
    # Layers top to bottom: cli, then io and mapping side by side, then kernel.
    bands = [('cli', [r for r in rooms if layer_of(r) == 'cli']), ('io', [r for r in rooms if layer_of(r) == 'io']),
             ('mapping', [r for r in rooms if layer_of(r) == 'mapping']),
             ('kernel', [r for r in rooms if layer_of(r) == 'kernel'])]
    x0, y = 20, 60
    layout = {}
    for layer, members in bands:
        rows = {}
        for r in members:
            rows.setdefault(lv[r], []).append(r)
        layout[layer] = [rows[k] for k in sorted(rows, reverse=True)]
    # io and mapping share the middle band: io on the left, mapping on the right.
    width_cols = {'io': max(len(r) for r in layout['io']), 'mapping': max(len(r) for r in layout['mapping'])}
    mid_rows = max(len(layout['io']), len(layout['mapping']))
    arch_w = (width_cols['io'] + width_cols['mapping']) * (box_w + gap_x) + 40
    band_tops = {}

    def place(layer, left, top):
        for i, row in enumerate(layout[layer]):
            for j, r in enumerate(row):
                pos[r] = (left + j * (box_w + gap_x), top + i * (box_h + gap_y))

    band_tops['cli'] = y
    # The interfaces side by side in one row, centred.
    top_row = [r for row in layout['cli'] for r in row]
    top_w = len(top_row) * (box_w + gap_x) - gap_x
    for j, r in enumerate(sorted(top_row)):
        pos[r] = (x0 + arch_w / 2 - top_w / 2 + j * (box_w + gap_x), y + 24)
    y += 24 + box_h + 40
    band_tops['mid'] = y
    place('io', x0 + 10, y + 24)
    place('mapping', x0 + 10 + width_cols['io'] * (box_w + gap_x) + 30, y + 24)
    y += 24 + mid_rows * (box_h + gap_y) + 20
    band_tops['kernel'] = y
    kw = len(layout['kernel'][0]) * (box_w + gap_x)
    for i, row in enumerate(layout['kernel']):
        for j, r in enumerate(row):
            pos[r] = (x0 + (arch_w - kw) / 2 + j * (box_w + gap_x), y + 24 + i * (box_h + gap_y))
    y += 24 + len(layout['kernel']) * (box_h + gap_y) + 10
    arch_h = y

    flow_x = x0 + arch_w + 30
    flow_row = 34
    height = max(arch_h, 60 + len(FLOW) * flow_row + 40) + 20
    width = flow_x + 560
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="0 0 %d %d" '
           'font-family="DejaVu Sans, Arial, sans-serif">' % (width, height, width, height),
           '<rect width="100%" height="100%" fill="white"/>',
           '<defs><marker id="a" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" markerHeight="7" '
           'orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="#777"/></marker>'
           '<marker id="b" viewBox="0 0 10 10" refX="6" refY="5" markerWidth="3" markerHeight="3" '
           'orient="auto"><path d="M0,0 L10,5 L0,10 z" fill="#777"/></marker></defs>',
           '<text x="20" y="30" font-size="18" font-weight="bold">vsdm: layers and rooms '
           '(arrows: #include between rooms, read from the sources)</text>',
           '<text x="%d" y="30" font-size="18" font-weight="bold">the data flow of vsdm map</text>' % flow_x]
    # Layer bands.
    def band(label, layer, top, bottom, left=x0, right=x0 + arch_w):
        out.append('<rect x="%d" y="%d" width="%d" height="%d" rx="8" fill="%s" fill-opacity="0.35" stroke="%s"/>'
                   % (left, top, right - left, bottom - top, COLOURS[layer], EDGE[layer]))
        out.append('<text x="%d" y="%d" font-size="13" font-weight="bold" fill="%s">%s</text>'
                   % (left + 8, top + 17, EDGE[layer], esc(label)))
    band('cli/ and python/: the tool and the Python module, thin; use io/ and mapping/', 'cli', band_tops['cli'], band_tops['cli'] + 24 + box_h + 12)
    io_right = x0 + 10 + width_cols['io'] * (box_w + gap_x) + 10
    band('io/: formats and organ models (uses kernel/)', 'io', band_tops['mid'], band_tops['kernel'] - 14, x0, io_right)
    band('mapping/: mSDM and vSDM (uses kernel/)', 'mapping', band_tops['mid'], band_tops['kernel'] - 14, io_right + 10, x0 + arch_w)
    band('kernel/: mesh model and the exact layer (uses nothing else of vsdm)', 'kernel', band_tops['kernel'], arch_h)
    # Room edges inside a layer; between layers one broad arrow per pair.
    for src in sorted(graph):
        for dst in sorted(graph[src]):
            if src not in pos or dst not in pos or layer_of(src) != layer_of(dst):
                continue
            (sx, sy), (dx, dy) = pos[src], pos[dst]
            if dy == sy:
                y1 = y2 = sy + box_h / 2
                x1, x2 = (sx + box_w, dx) if dx > sx else (sx, dx + box_w)
            else:
                x1, x2 = sx + box_w / 2, dx + box_w / 2
                y1, y2 = (sy + box_h, dy) if dy > sy else (sy, dy + box_h)
            out.append('<line x1="%.0f" y1="%.0f" x2="%.0f" y2="%.0f" stroke="%s" stroke-opacity="0.7" '
                       'stroke-width="1.2" marker-end="url(#a)"/>' % (x1, y1, x2, y2, EDGE[layer_of(src)]))
    layer_deps = sorted({(layer_of(a), layer_of(b)) for a in graph for b in graph[a] if layer_of(a) != layer_of(b)})
    anchors = {'cli': (x0 + arch_w / 2, band_tops['cli'] + 24 + box_h + 12),
               'io': ((x0 + io_right) / 2, band_tops['kernel'] - 14),
               'mapping': ((io_right + 10 + x0 + arch_w) / 2, band_tops['kernel'] - 14)}
    tops = {'io': ((x0 + io_right) / 2, band_tops['mid']), 'mapping': ((io_right + 10 + x0 + arch_w) / 2, band_tops['mid']),
            'kernel': (None, band_tops['kernel'])}
    for a, b in layer_deps:
        if a not in anchors:
            continue
        x1, y1 = anchors[a]
        x2, y2 = tops[b]
        if x2 is None:
            x2 = x1
        out.append('<line x1="%.0f" y1="%.0f" x2="%.0f" y2="%.0f" stroke="%s" stroke-width="5" stroke-opacity="0.45" '
                   'marker-end="url(#b)"/>' % (x1, y1, x2, y2 - 2, EDGE[a]))
    for r in rooms:
        x, yy = pos[r]
        layer = layer_of(r)
        out.append('<rect x="%d" y="%d" width="%d" height="%d" rx="5" fill="%s" stroke="%s" stroke-width="1.4"/>'
                   % (x, yy, box_w, box_h, COLOURS[layer], EDGE[layer]))
        out.append('<text x="%d" y="%d" font-size="13" font-weight="bold">%s/</text>' % (x + 7, yy + 17, esc(r)))
        out.append('<text x="%d" y="%d" font-size="9.5">%s</text>' % (x + 7, yy + 34, esc(ROOMS[r])))
    # The flow lane.
    fy = 60
    for i, (step, where, text) in enumerate(FLOW):
        yy = fy + i * flow_row
        colour = EDGE[layer_of(where[0])] if step not in ('check', 'certify') else '#b22222'
        out.append('<circle cx="%d" cy="%d" r="11" fill="%s"/>' % (flow_x + 12, yy + 12, colour))
        out.append('<text x="%d" y="%d" font-size="10" fill="white" text-anchor="middle" font-weight="bold">%d</text>'
                   % (flow_x + 12, yy + 16, i + 1))
        out.append('<text x="%d" y="%d" font-size="12.5" font-weight="bold">%s</text>' % (flow_x + 30, yy + 10, esc(step)))
        out.append('<text x="%d" y="%d" font-size="11">%s</text>' % (flow_x + 92, yy + 10, esc(text)))
        out.append('<text x="%d" y="%d" font-size="9.5" fill="#666">%s</text>'
                   % (flow_x + 92, yy + 24, esc(', '.join(w + '/' for w in where))))
        if i + 1 < len(FLOW):
            out.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="#bbb" stroke-width="2"/>'
                       % (flow_x + 12, yy + 23, flow_x + 12, yy + flow_row + 1))
    ny = fy + len(FLOW) * flow_row + 4
    out.append('<text x="%d" y="%d" font-size="11" fill="#b22222">after every step from check to v8: the exact census '
               '(kernel/exact/), in one place</text>' % (flow_x, ny))
    out.append('<text x="%d" y="%d" font-size="11" fill="#b22222">a later step never starts silently from a state the '
               'census flagged</text>' % (flow_x, ny + 16))
    out.append('</svg>')
    return '\n'.join(out) + '\n'


def main(argv):
    graph = scan()
    unknown = sorted(set(graph) - set(ROOMS))
    problems = violations(graph) + ['cycle between rooms: ' + c for c in cycles(graph)]
    problems += ['room %s has no line in ROOMS (docs/architecture.py)' % r for r in unknown]
    target = os.path.join(ROOT, 'docs', 'architecture.svg')
    picture = svg(graph) if not unknown else ''
    if '--check' in argv:
        if not unknown:
            current = open(target, encoding='utf-8').read() if os.path.exists(target) else ''
            if current != picture:
                problems.append('docs/architecture.svg is stale: run python3 docs/architecture.py')
        for p in problems:
            print('architecture: ' + p)
        print('architecture: %d rooms, %d room dependencies, %s'
              % (len(graph), sum(len(d) for d in graph.values()), 'ok' if not problems else 'FAILED'))
        return 1 if problems else 0
    if problems:
        for p in problems:
            print('architecture: ' + p)
        return 1
    tmp = target + '.tmp'
    with open(tmp, 'w', encoding='utf-8') as f:
        f.write(picture)
    os.replace(tmp, target)
    print('wrote docs/architecture.svg: %d rooms, %d room dependencies' % (len(graph), sum(len(d) for d in graph.values())))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
