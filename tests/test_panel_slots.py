import numpy as np
import pytest

from service.pattern import panel_slots


def test_there_are_39_slots_covering_75_names():
    assert panel_slots.NUM_SLOTS == 39
    assert len(panel_slots.ALL_PANEL_NAMES) == 75


def test_every_panel_name_in_the_shared_data_has_a_slot_and_its_label(shared_specs):
    for _, spec in shared_specs:
        for name, panel in spec.pattern.panels.items():
            panel_slots.slot_of(name)
            assert panel_slots.panel_label(name) == panel.label, name


def test_the_paper_order_upper_body_first():
    assert panel_slots.slot_of("right_sleeve_b") == 0
    assert panel_slots.slot_of("wb_front") == 23
    assert panel_slots.slot_of("pant_f_l") == panel_slots.slot_of("skirt_front") == panel_slots.slot_of("skirt_panel_0") == 24
    assert panel_slots.slot_of("pant_r_cuff_skirt_b") == panel_slots.slot_of("ins_skirt_back_1") == 29
    assert panel_slots.slot_of("skirt_panel_14") == 38


def test_an_unknown_panel_name_is_a_clear_error():
    with pytest.raises(panel_slots.PanelNameError, match="'pocket'"):
        panel_slots.slot_of("pocket")


def test_two_bottoms_in_one_pattern_are_an_error():
    with pytest.raises(panel_slots.PanelNameError, match="different bottoms"):
        panel_slots.pattern_bottom_family(["pant_f_l", "skirt_panel_3"])


def test_mirrored_slots_swap_left_and_right_and_keep_the_bottoms():
    from service.pattern.panel_slots import FIRST_BOTTOM_SLOT, MIRRORED_SLOTS, NUM_SLOTS, UPPER_SLOTS, occupied_slots

    assert sorted(MIRRORED_SLOTS) == list(range(NUM_SLOTS))  # a permutation
    np.testing.assert_array_equal(MIRRORED_SLOTS[MIRRORED_SLOTS], np.arange(NUM_SLOTS))  # its own inverse
    assert UPPER_SLOTS[MIRRORED_SLOTS[UPPER_SLOTS.index("sl_right_cuff_skirt_b")]] == "sl_left_cuff_skirt_b"
    assert UPPER_SLOTS[MIRRORED_SLOTS[UPPER_SLOTS.index("wb_front")]] == "wb_front"
    np.testing.assert_array_equal(MIRRORED_SLOTS[FIRST_BOTTOM_SLOT:], np.arange(FIRST_BOTTOM_SLOT, NUM_SLOTS))
    filled = occupied_slots(["right_sleeve_f", "right_ftorso", "left_ftorso", "skirt_front"])
    assert filled.sum() == 4 and set(np.nonzero(filled[MIRRORED_SLOTS])[0]) == {6, 2, 4, FIRST_BOTTOM_SLOT}


def _slots(*names_or_bottom: str | int) -> np.ndarray:
    """Filled slots from upper panel names and bottom slot indices (0..14)."""
    from service.pattern.panel_slots import FIRST_BOTTOM_SLOT, NUM_SLOTS, slot_of

    occupied = np.zeros(NUM_SLOTS, dtype=bool)
    for item in names_or_bottom:
        occupied[FIRST_BOTTOM_SLOT + item if isinstance(item, int) else slot_of(item)] = True
    return occupied


def test_every_shared_sample_fills_a_makeable_set(shared_specs):
    from service.pattern.panel_slots import MIRRORED_SLOTS, makeable_slots, occupied_slots

    for path, spec in shared_specs:
        occupied = occupied_slots(spec.pattern.panels)
        assert makeable_slots(occupied), path.parent.name
        assert makeable_slots(occupied[MIRRORED_SLOTS]), path.parent.name  # its mirror image is a garment too


TORSO = ("right_ftorso", "right_btorso", "left_ftorso", "left_btorso")
RIGHT_SLEEVE = ("right_sleeve_f", "right_sleeve_b")


@pytest.mark.parametrize("occupied, makeable", [
    ((), True),  # nothing: not a garment, but no panel out of place either
    ((0, 1), True),  # a skirt's front and back
    ((0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11), True),  # twelve gores, or five tier pairs, or pants with both cuffs
    ((0, 1, 2, 3, 8, 9, 10, 11), True),  # pants with band cuffs
    ((0, 1, 2, 3, 4), True),  # a five-panel skirt
    ((0,), False),  # a skirt's front alone
    ((0, 1, 2), False),  # half of a tier pair
    (tuple(range(12)) + (13,), False),  # a gap after twelve gores
    ((0, 1, 2, 3, 4, 5, 6, 7, 9), False),  # a gap after four pairs
    (TORSO, True),
    (TORSO + RIGHT_SLEEVE + ("sl_right_cuff_f", "sl_right_cuff_b"), True),
    (TORSO[:2], False),  # half a torso
    (TORSO + ("right_sleeve_f",), False),  # a sleeve's front without its back
    (RIGHT_SLEEVE, False),  # a sleeve without a torso
    (TORSO + ("left_sleeve_f", "left_sleeve_b", "sl_right_cuff_f", "sl_right_cuff_b"), False),  # a cuff on the bare arm
    (TORSO + ("left_collar_back", "left_collar_front"), False),  # half a collar
    (TORSO + ("wb_front",), False),
])
def test_makeable_slots_reads_gaps_and_halves(occupied, makeable):
    from service.pattern.panel_slots import makeable_slots

    assert makeable_slots(_slots(*occupied)) is makeable
