#!/usr/bin/env python3
"""Which stage headers are public (issue 10's rule), checked or applied.

A header of a stage stays public, in include/sonarslam/<stage>/ (installed), when it is
included from outside its own stage (another src/<stage>, tools/, examples/) or by a public
header (include/sonarslam/sonarslam.h or another public stage header); every other one is
internal and lives beside its sources in src/<stage>/, included as "<stage>/x.h" (the stage
targets and the tests have src/ as a private include directory; tests do not count as users).

    tools/internal_headers.py           lists the headers and what the rule says of each
    tools/internal_headers.py --check   exit 1 naming every header on the wrong side
    tools/internal_headers.py --apply   git mv every public header the rule makes internal to
                                        src/<stage>/ and rewrites its includes (run in the
                                        checkout; the moves are left for you to commit)
"""
import os
import re
import subprocess
import sys

CODE = ('.h', '.hpp', '.cpp', '.cc')
# Public by design, whoever includes them today: the API a robot program may use beside the
# facade. The detectors as MRPT observation processors on CObservationRange are what the
# project exists for (README, "Point and line features as MRPT observation processors").
API = {'detect/observation_processors.h'}
# <sonarslam/<stage>/x.h> (public) and "<stage>/x.h" (internal, through src/).
PUBLIC_INCLUDE = re.compile(r'^\s*#\s*include\s*<sonarslam/([a-z_]+/[A-Za-z0-9_]+\.h)>', re.M)
INTERNAL_INCLUDE = re.compile(r'^\s*#\s*include\s*"([a-z_]+/[A-Za-z0-9_]+\.h)"', re.M)


def tracked():
    return subprocess.check_output(['git', 'ls-files'], text=True).split()


def user_stage(path):
    """The stage a file belongs to, 'outside' for tools/ and examples/, None for tests."""
    parts = path.split('/')
    if parts[0] == 'src':
        return parts[1]
    if parts[0] == 'include' and len(parts) == 4:
        return parts[2]
    if parts[0] == 'include':
        return 'facade'  # include/sonarslam/sonarslam.h
    if parts[0] in ('tools', 'examples'):
        return 'outside'
    return None


def main():
    files = [f for f in tracked() if os.path.exists(f)]
    public_headers = {f[len('include/sonarslam/'):] for f in files
                      if f.startswith('include/sonarslam/') and f.count('/') == 3 and f.endswith('.h')}
    internal_headers = {f[len('src/'):] for f in files
                        if f.startswith('src/') and f.count('/') == 2 and f.endswith('.h')
                        and user_stage(f) != 'facade'}
    headers = public_headers | internal_headers
    includes = {}
    for f in files:
        if f.endswith(CODE) and user_stage(f) is not None:
            with open(f, errors='replace') as text:
                body = text.read()
            includes[f] = {h for h in PUBLIC_INCLUDE.findall(body) + INTERNAL_INCLUDE.findall(body)
                           if h in headers}
    # Seeds: the API by design, and what is included from outside its stage or by the facade.
    public = set(API) & headers
    for f, used in includes.items():
        for h in used:
            if user_stage(f) != h.split('/')[0] or f == 'include/sonarslam/sonarslam.h':
                public.add(h)
    # Closure: what a public header includes is public.
    grew = True
    while grew:
        grew = False
        for h in list(public):
            for path in ('include/sonarslam/' + h, 'src/' + h):
                for g in includes.get(path, ()):
                    if g not in public:
                        public.add(g)
                        grew = True
    to_move = sorted(public_headers - public)
    to_publish = sorted(internal_headers & public)
    mode = sys.argv[1] if len(sys.argv) > 1 else ''
    if mode == '--check':
        for h in to_move:
            print(f'include/sonarslam/{h}: used only inside its stage: belongs in src/{h}')
        for h in to_publish:
            print(f'src/{h}: used outside its stage or by a public header: belongs in '
                  f'include/sonarslam/{h}')
        return 1 if to_move or to_publish else 0
    if mode == '--apply':
        for h in to_move:
            subprocess.check_call(['git', 'mv', 'include/sonarslam/' + h, 'src/' + h])
        # Includes of every header now in src/ (those moved and those a merge brought back
        # in the <sonarslam/...> form).
        moved = set(to_move) | (internal_headers - public)
        pattern = re.compile(r'#(\s*)include\s*<sonarslam/([a-z_]+/[A-Za-z0-9_]+\.h)>')
        for f in tracked():
            if not f.endswith(CODE) or not os.path.exists(f):
                continue
            with open(f, errors='replace') as text:
                body = text.read()
            new = pattern.sub(lambda m: f'#{m.group(1)}include "{m.group(2)}"'
                              if m.group(2) in moved else m.group(0), body)
            if new != body:
                with open(f, 'w') as text:
                    text.write(new)
        print(f'moved {len(to_move)}: ' + ' '.join(to_move))
        if to_publish:
            print('to move back to include/ by hand: ' + ' '.join(to_publish))
        return 0
    print(f'{len(headers)} stage headers: {len(public)} public, {len(headers) - len(public)} internal')
    for h in sorted(headers):
        where = 'include/sonarslam' if h in public_headers else 'src'
        print(f'  {"public  " if h in public else "internal"} {where}/{h}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
