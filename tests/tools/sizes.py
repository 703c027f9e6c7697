#!/usr/bin/python3
# The size rule of docs/architecture.md: lists every function over N lines and every file over M lines
# under the given folders (default src/) and exits 1 when there is one. A function is a line at indent 0
# or 2 that opens a parameter list, up to the closing brace at the same indent.
# Usage: sizes.py [N=80] [M=500] [folder ...]
import re,sys,glob
N=int(sys.argv[1]) if len(sys.argv)>1 else 80
M=int(sys.argv[2]) if len(sys.argv)>2 else 500
roots=sys.argv[3:] or ['src']
files=[]
bad=[]
for root in roots:
    files+=glob.glob(root+'/**/*.cc',recursive=True)+glob.glob(root+'/**/*.h',recursive=True)
for f in sorted(files):
    L=open(f).read().split('\n')
    if len(L)>M:
        print(f"FILE {f} {len(L)}"); bad.append(f)
    i=0
    while i<len(L):
        line=L[i]
        m=re.match(r'^(\s{0,2})[A-Za-z_][\w:<>,\s\*&~]*\(',line)
        if m and not re.match(r'^\s*(if|for|while|switch|else|return|namespace|struct|class|using|typedef)\b',line):
            ind=len(m.group(1))
            j=i
            while j<len(L) and '{' not in L[j] and ';' not in L[j]: j+=1
            if j<len(L) and '{' in L[j] and not L[j].rstrip().endswith('}') and not L[j].rstrip().endswith('};'):
                k=j+1
                while k<len(L) and not re.match(r'^\s{%d}\}'%ind,L[k]): k+=1
                n=k-i+1
                if n>N:
                    print(f"FUNC {f}:{i+1} {n} {line.strip()[:70]}"); bad.append(f)
                i=k+1; continue
        i+=1
sys.exit(1 if bad else 0)
