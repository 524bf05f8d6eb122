"""The suite's summary lists every retry a test records (conftest.py, record_retry) and counts them, none
included: a retry that passes must not hide why it was needed (issue 28)."""

import os
import subprocess
import sys

from graph_runs import ROOT

RETRYING_TESTS = '''
def test_retries_twice(record_retry):
    record_retry('first reason')
    record_retry('second reason')


def test_no_retry():
    pass
'''


def run_pytest(tmp_path, source):
    (tmp_path / 'test_sample.py').write_text(source)
    # The project's conftest.py as a plugin of a pytest run of its own, on a test file outside the suite.
    return subprocess.run([sys.executable, '-m', 'pytest', '-p', 'no:cacheprovider', '-p', 'conftest', '-q',
                           '--rootdir', str(tmp_path), str(tmp_path / 'test_sample.py')],
                          cwd=tmp_path, env={**os.environ, 'PYTHONPATH': f"{ROOT}:{os.environ.get('PYTHONPATH', '')}"},
                          capture_output=True, text=True, timeout=120)


def test_every_retry_is_listed_and_counted(tmp_path):
    result = run_pytest(tmp_path, RETRYING_TESTS)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = result.stdout.splitlines()
    assert sum('2 retries in this run' in line for line in lines) == 1, result.stdout
    retries = [line for line in lines if line.startswith('RETRY ')]
    assert retries == ['RETRY test_sample.py::test_retries_twice: first reason',
                       'RETRY test_sample.py::test_retries_twice: second reason'], result.stdout
    assert '2 passed' in lines[-1], result.stdout


def test_a_run_without_retries_says_so(tmp_path):
    result = run_pytest(tmp_path, 'def test_nothing():\n    pass\n')
    assert result.returncode == 0, result.stdout + result.stderr
    assert sum('0 retries in this run' in line for line in result.stdout.splitlines()) == 1, result.stdout
    assert not [line for line in result.stdout.splitlines() if line.startswith('RETRY ')], result.stdout
