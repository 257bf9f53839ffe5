#!/usr/bin/env python3
"""The layer rule of docs/architecture.md, checked on the tree and the build.

1. Includes: a source file in folder F includes project headers only from the
   folders F may use (LAYERS below); tests and benchmarks may use any.
2. libtorch headers appear only in the folders that may link libtorch.
3. The synthetic generator (models/cohort) is linked by no learning target:
   only the offline tool screener-lab (which generates cohorts) and tests.
4. Link graph (cmake --graphviz of the build tree): the plain-C++ targets reach
   no libtorch; screener-server reaches it only through screener_torchscript;
   the client `screener` reaches none, and `ldd` of the built client lists none.

Usage: layers_test.py SOURCE_DIR BUILD_DIR. Prints each finding as
`file:line: problem` and exits 1 when there is one.
"""
import os
import re
import subprocess
import sys
import tempfile

# folder -> the project folders its files may include from (itself implied).
LAYERS = {
    'common': [],
    'common/api': ['common'],
    'models/text': ['common'],
    'models/torchscript': ['common', 'models/text'],
    'models/learn': ['common', 'models/text'],
    'models/cohort': ['common'],
    'models/agent': ['common', 'models/text'],
    'models/runtime': ['common', 'models/text', 'models/agent'],
    'models/trainer': ['common', 'models/text', 'models/torchscript', 'models/learn',
                       'models/agent', 'models/runtime'],
    'models/eval': ['common', 'models/text', 'models/torchscript', 'models/learn',
                    'models/agent', 'models/runtime', 'models/trainer'],
    'models/tools': ['common', 'models/text', 'models/torchscript', 'models/learn',
                     'models/cohort', 'models/agent', 'models/runtime', 'models/trainer',
                     'models/eval'],
    'server/store': ['common'],
    'server/service': ['common', 'common/api', 'models/text', 'models/agent', 'models/runtime',
                       'server/store'],
    'server': ['common', 'common/api', 'models/text', 'models/torchscript', 'models/agent',
               'models/runtime', 'server/store', 'server/service'],
    'server/tools': ['server'],
    'client': ['common', 'common/api', 'models/text', 'models/agent', 'models/runtime',
               'server/store'],
    'client/cli': ['client'],
}
TORCH_FOLDERS = {'models/torchscript', 'models/learn', 'models/trainer', 'models/eval',
                 'models/tools'}
# Targets that must not reach libtorch at link time.
PLAIN_TARGETS = ['screener_common', 'screener_api', 'screener_text', 'screener_cohort',
                 'screener_agent', 'screener_runtime', 'screener_store', 'screener_service',
                 'screener_client', 'screener']
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def folder_of(path):
    return os.path.dirname(path)


def owner(header):
    """The layer folder a project header belongs to, or None (not ours)."""
    d = os.path.dirname(header)
    return d if d in LAYERS else None


def check_includes(src, findings):
    for dirpath, _, files in os.walk(src):
        rel_dir = os.path.relpath(dirpath, src)
        if rel_dir.split(os.sep)[0] in ('.git', 'build', 'tests', 'node_modules') or \
                rel_dir.startswith('build'):
            continue
        for f in files:
            if not f.endswith(('.h', '.cpp')):
                continue
            rel = os.path.join(rel_dir, f)
            layer = folder_of(rel)
            if layer not in LAYERS:
                findings.append(f'{rel}:1: folder {layer} is not a layer of docs/architecture.md')
                continue
            allowed = set(LAYERS[layer]) | {layer}
            with open(os.path.join(src, rel), encoding='utf-8') as fh:
                for n, line in enumerate(fh, 1):
                    m = INCLUDE.match(line)
                    if not m:
                        continue
                    kind, target = m.groups()
                    if kind == '<' and (target.startswith('torch/') or target.startswith('ATen/')):
                        if layer not in TORCH_FOLDERS:
                            findings.append(f'{rel}:{n}: libtorch header <{target}> outside '
                                            f'the libtorch layers')
                        continue
                    if kind != '"':
                        continue
                    o = owner(target)
                    if o is None:
                        continue
                    if o not in allowed:
                        findings.append(f'{rel}:{n}: {layer} may not include {target} '
                                        f'(layer {o})')


def check_cohort_users(src, findings):
    for dirpath, _, files in os.walk(src):
        rel_dir = os.path.relpath(dirpath, src)
        if rel_dir.startswith(('.git', 'build', 'tests')):
            continue
        if 'CMakeLists.txt' in files and rel_dir not in ('models/cohort', 'models/tools'):
            rel = os.path.join(rel_dir, 'CMakeLists.txt')
            with open(os.path.join(src, rel)) as fh:
                for n, line in enumerate(fh, 1):
                    if 'screener_cohort' in line and not line.lstrip().startswith('#'):
                        findings.append(f'{rel}:{n}: links the synthetic generator '
                                        f'(only screener-lab and tests may)')


def link_graph(build):
    with tempfile.TemporaryDirectory() as tmp:
        dot = os.path.join(tmp, 'deps.dot')
        subprocess.run(['cmake', f'--graphviz={dot}', '.'], cwd=build, check=True,
                       stdout=subprocess.DEVNULL)
        names, edges = {}, {}
        with open(dot) as fh:
            for line in fh:
                m = re.match(r'\s*"(node\d+)"\s*\[\s*label\s*=\s*"([^"]+)"', line)
                if m:
                    names[m.group(1)] = m.group(2)
                m = re.match(r'\s*"(node\d+)"\s*->\s*"(node\d+)"', line)
                if m:
                    edges.setdefault(m.group(1), []).append(m.group(2))
    by_name = {v: k for k, v in names.items()}
    return names, edges, by_name


def reaches_torch(start, names, edges, stop=()):
    seen, todo, path = set(), [(start, [names[start]])], None
    while todo:
        node, trail = todo.pop()
        if node in seen:
            continue
        seen.add(node)
        label = names[node]
        if 'torch' in label.lower() and label != 'screener_torchscript' or 'c10' in label:
            return trail
        if label in stop:
            continue
        for nxt in edges.get(node, []):
            todo.append((nxt, trail + [names[nxt]]))
    return path


def check_links(build, findings):
    names, edges, by_name = link_graph(build)
    for t in PLAIN_TARGETS:
        if t not in by_name:
            continue
        trail = reaches_torch(by_name[t], names, edges)
        if trail:
            findings.append(f'{t}: links libtorch through ' + ' -> '.join(trail))
    if 'screener-server' in by_name:
        trail = reaches_torch(by_name['screener-server'], names, edges,
                              stop=('screener_torchscript',))
        if trail:
            findings.append('screener-server: reaches libtorch other than through '
                            'screener_torchscript: ' + ' -> '.join(trail))


def check_ldd(build, findings):
    """The built client loads no libtorch (the link graph could miss a flag)."""
    exe = os.path.join(build, 'bin', 'screener')
    if not os.path.exists(exe):
        findings.append(f'{exe}: not built')
        return
    out = subprocess.run(['ldd', exe], capture_output=True, text=True).stdout
    for line in out.splitlines():
        if 'torch' in line or 'libc10' in line:
            findings.append(f'{exe}: loads {line.strip()}')


def main():
    src, build = sys.argv[1], sys.argv[2]
    findings = []
    check_includes(src, findings)
    check_cohort_users(src, findings)
    check_links(build, findings)
    check_ldd(build, findings)
    for f in findings:
        print(f)
    print(f'layers: {len(findings)} finding(s)')
    return 1 if findings else 0


if __name__ == '__main__':
    sys.exit(main())
