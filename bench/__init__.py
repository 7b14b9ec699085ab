"""scenechat's benchmarks: programs that print figures and can write a JSON report.

python -m bench                 everything at full size (about two minutes)
python -m bench --quick         smaller sizes, for a first look
python -m bench --only scale    one group: scale, m1, reference
python -m bench --json report.json
"""
