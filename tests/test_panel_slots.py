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
