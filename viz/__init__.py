"""Everything rerun: the recording of a session and reading it back.

viz observes finished turns (`Recorder`, registered with the dialogue manager through the
`scenechat.viz` entry points); nothing outside this package imports rerun.
"""
