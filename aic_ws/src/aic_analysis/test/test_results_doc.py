"""docs/results.md is generated from the results directories' own summaries (results_doc)."""

import json

import pytest

from aic_analysis.results_doc import main, results_document


def make_run(directory, name, table):
    directory.mkdir()
    (directory / 'summary.json').write_text(json.dumps({'experiment': name, 'controllers': {}}))
    (directory / 'summary.md').write_text(f'# {name} (elbow), 19.0 s sim time\n\n{table}\n')
    return directory


def test_every_directory_gives_its_tables_in_order(tmp_path):
    first = make_run(tmp_path / 'elbow', 'elbow', '| controller | peak |\n|---|---|\n| JAIC | 6.9 |')
    second = make_run(tmp_path / 'shoulder', 'shoulder', '| controller | peak |\n|---|---|\n| MSC | 23.2 |')
    text = results_document([second, first])
    assert text.index('## shoulder (elbow), 19.0 s sim time') < text.index('## elbow (elbow), 19.0 s sim time')
    assert '| MSC | 23.2 |' in text and '| JAIC | 6.9 |' in text
    assert f'`{first}`, analysed ' in text
    assert text.count('\n# ') == 0 and text.startswith('# Measured results')   # one title: the document's


def test_a_directory_without_its_summary_is_named(tmp_path, capsys):
    make_run(tmp_path / 'elbow', 'elbow', '| a |')
    (tmp_path / 'empty').mkdir()
    assert main([str(tmp_path / 'elbow'), str(tmp_path / 'empty'), '--output', str(tmp_path / 'r.md')]) == 1
    assert 'empty: no summary.json' in capsys.readouterr().err
    (tmp_path / 'elbow' / 'summary.md').unlink()
    with pytest.raises(FileNotFoundError, match='no summary.md'):
        results_document([tmp_path / 'elbow'])


def test_the_stills_of_a_run_are_copied_next_to_the_document_and_shown(tmp_path):
    run = make_run(tmp_path / 'elbow', 'elbow', '| controller | peak |\n|---|---|\n| JAIC | 6.9 |')
    (run / 'stills').mkdir()
    for name in ('elbow_1_step-1.png', 'elbow_2_step-2.png'):
        (run / 'stills' / name).write_bytes(b'png of ' + name.encode())
    (run / 'video.json').write_text(json.dumps({'video': str(run / 'elbow.mp4'), 'stills': [
        {'file': str(run / 'stills' / 'elbow_1_step-1.png'), 'label': 'step 1', 'time': 7.0},
        {'file': str(run / 'stills' / 'elbow_2_step-2.png'), 'label': 'step 2', 'time': 13.0}]}))
    docs = tmp_path / 'docs'
    (docs / 'stills' / 'elbow').mkdir(parents=True)
    (docs / 'stills' / 'elbow' / 'elbow_3_step-3.png').write_bytes(b'from an earlier run')
    assert main([str(run), '--output', str(docs / 'results.md')]) == 0
    text = (docs / 'results.md').read_text()
    assert '![step 1 at 7.0 s](stills/elbow/elbow_1_step-1.png)' in text
    assert '![step 2 at 13.0 s](stills/elbow/elbow_2_step-2.png)' in text
    assert text.index('elbow_1_step-1.png') < text.index('| JAIC | 6.9 |')     # the picture before the tables
    assert sorted(p.name for p in (docs / 'stills' / 'elbow').iterdir()) == ['elbow_1_step-1.png',
                                                                           'elbow_2_step-2.png']
    assert (docs / 'stills' / 'elbow' / 'elbow_2_step-2.png').read_bytes() == b'png of elbow_2_step-2.png'
