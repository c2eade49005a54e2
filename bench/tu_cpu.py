#!/usr/bin/env python3
# CPU seconds (user + sys) of compiling each translation unit of a compilation database whose file
# matches a pattern, one at a time (docs/reliability.md, "CI time"):
#   bench/tu_cpu.py BUILD/compile_commands.json '/src/cli/[^/]*\.cpp$'
# Each compile command runs by argument vector in its directory (it rewrites that build's object).
import json,sys,subprocess,os,shlex,re
db=json.load(open(sys.argv[1])); pat=re.compile(sys.argv[2])
tot=0;n=0
for e in db:
    if not pat.search(e['file']): continue
    cmd=e['command']
    # drop output to /dev/null-ish: keep -o as is (in build dir)
    p=subprocess.Popen(shlex.split(cmd),cwd=e['directory'],stdout=subprocess.DEVNULL,stderr=subprocess.PIPE)
    _,status,ru=os.wait4(p.pid,0)
    err=p.stderr.read().decode()
    c=ru.ru_utime+ru.ru_stime; tot+=c; n+=1
    print(f"{c:7.1f} {os.path.basename(e['file'])} rc={status>>8}", flush=True)
    if status: print(err[:2000])
print(f"TOTAL {tot:.1f} CPU-s over {n} files")
