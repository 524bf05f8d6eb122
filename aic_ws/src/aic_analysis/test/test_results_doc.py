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
