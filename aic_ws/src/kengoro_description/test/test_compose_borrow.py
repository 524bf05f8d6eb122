"""compose's ``borrow``: a description takes named muscles of another model with their wraps and the
obstacles those go over, after its own; an unknown muscle is refused."""

import pytest

from kengoro_description.compose import expand

LENDER = {'muscles': [{'name': 'a', 'joints': ['j'], 'route': [1]}, {'name': 'b', 'joints': ['j'], 'route': [2]},
                      {'name': 'c', 'joints': ['j'], 'route': [3]}],
          'actual_robot': {'obstacles': [{'name': 'cover_a'}, {'name': 'cover_c'}],
                           'wraps': [{'muscle': 'a', 'obstacle': 'cover_a'}, {'muscle': 'c', 'obstacle': 'cover_c'}],
                           'guides': [{'muscle': 'b', 'segment': 0}]}}


def test_borrowed_muscles_come_with_their_wraps_guides_and_obstacles_after_the_own():
    data = {'muscles': [{'name': 'own', 'joints': ['j'], 'route': [0]}],
            'actual_robot': {'obstacles': [{'name': 'own_cover'}], 'wraps': []},
            'borrow': [{'model': 'lender', 'muscles': ['b', 'a']}]}
    out = expand(data, lambda model: LENDER)
    assert [m['name'] for m in out['muscles']] == ['own', 'b', 'a']
    assert out['actual_robot']['obstacles'] == [{'name': 'own_cover'}, {'name': 'cover_a'}]
    assert out['actual_robot']['wraps'] == [{'muscle': 'a', 'obstacle': 'cover_a'}]
    assert out['actual_robot']['guides'] == [{'muscle': 'b', 'segment': 0}]
    assert 'borrow' not in out and 'borrow' in data          # the input is left as it was


def test_a_muscle_the_lender_lacks_is_refused():
    with pytest.raises(ValueError, match=r"borrow: lender has no muscle \['z'\]"):
        expand({'muscles': [], 'borrow': [{'model': 'lender', 'muscles': ['a', 'z']}]}, lambda model: LENDER)
