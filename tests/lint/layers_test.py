#!/usr/bin/env python3
"""The layer rule of docs/architecture.md, checked on the tree and the build.

1. Includes: a source file in folder F includes project headers only from the
   folders F may use (LAYERS below); tests and benchmarks may use any.
2. libtorch headers appear only in the libtorch plugin (models/torch), but
   for libtorch's version header in models/learn/versions.cpp.
3. The synthetic generator (models/cohort) is linked by no learning target:
   only the offline tool screener-lab (which generates cohorts) and tests.
4. Link graph (cmake --graphviz of the build tree): no library or program
   reaches libtorch or the plugin's code at link time (they open the plugin,
   common/torch_plugin.h), and `ldd` of the three built programs lists no
   libtorch.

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
    'models/learn': ['common', 'models/text'],
    'models/cohort': ['common'],
    'models/agent': ['common', 'models/text'],
    'models/runtime': ['common', 'models/text', 'models/agent'],
    'models/trainer': ['common', 'models/text', 'models/learn', 'models/agent', 'models/runtime'],
    'models/torch': ['common', 'models/text', 'models/learn', 'models/agent', 'models/runtime',
                     'models/trainer'],
    'models/eval': ['common', 'models/text', 'models/learn', 'models/agent', 'models/runtime',
                    'models/trainer'],
    'models/tools': ['common', 'models/text', 'models/learn', 'models/cohort', 'models/agent',
                     'models/runtime', 'models/trainer', 'models/eval'],
    'server/store': ['common'],
    'server/service': ['common', 'common/api', 'models/text', 'models/agent', 'models/runtime',
                       'server/store'],
    'server': ['common', 'common/api', 'models/text', 'models/agent', 'models/runtime',
               'server/store', 'server/service'],
    'server/tools': ['server'],
    'client': ['common', 'common/api', 'models/text', 'models/agent', 'models/runtime',
               'server/store'],
    'client/cli': ['client'],
}
TORCH_FOLDERS = {'models/torch'}
# The one libtorch header outside the plugin: the version recorded in results.
TORCH_HEADER_EXCEPTIONS = {('models/learn/versions.cpp', 'torch/version.h')}
# Targets that must not reach libtorch (or the plugin's code) at link time.
PLAIN_TARGETS = ['screener_common', 'screener_api', 'screener_text', 'screener_cohort',
                 'screener_learn', 'screener_agent', 'screener_runtime', 'screener_trainer',
                 'screener_eval', 'screener_lab', 'screener_store', 'screener_service',
                 'screener_server', 'screener_client', 'screener', 'screener-lab',
                 'screener-server']
# Programs whose `ldd` must list no libtorch.
PLAIN_PROGRAMS = ['screener', 'screener-lab', 'screener-server']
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
                        if layer not in TORCH_FOLDERS and \
                                (rel, target) not in TORCH_HEADER_EXCEPTIONS:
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
        if label == 'screener_torch':
            # The plugin is a MODULE library: CMake cannot link it, so an edge
            # to it is a build-order dependency (built with the program).
            continue
        if 'torch' in label.lower() or 'c10' in label:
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


def check_ldd(build, findings):
    """The built programs load no libtorch (the link graph could miss a flag)."""
    for program in PLAIN_PROGRAMS:
        exe = os.path.join(build, 'bin', program)
        if not os.path.exists(exe):
            findings.append(f'{exe}: not built')
            continue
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
