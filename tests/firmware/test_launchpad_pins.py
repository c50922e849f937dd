"""The TM4C123 HAL's pins against what the EK-TM4C123GXL LaunchPad already wires to them
(its user's guide, schematic): the board ties PB6 to PD0 and PB7 to PD1 through 0 Ω resistors
R9 and R10, and puts its RGB LED on PF1–PF3 and its two switches on PF0 and PF4. A HAL pin on a
switch or an LED, or two HAL pins joined by a tie the firmware README does not tell the user to
remove, is a pin plan that cannot work on the board as shipped."""

import re

from adaptleg.firmware.host_library import firmware_directory

TIES = {frozenset({"PB6", "PD0"}): "R9", frozenset({"PB7", "PD1"}): "R10"}
TAKEN = {"PF0": "switch SW2", "PF1": "the red LED", "PF2": "the blue LED",
         "PF3": "the green LED", "PF4": "switch SW1"}  # fmt: skip


def _hal_pins() -> set[str]:
    """The pins the HAL's pin plan (its header comment) names."""
    source = (firmware_directory() / "hal" / "al_hal_tm4c123.c").read_text("utf-8")
    header = source[: source.index("*/")]
    return set(re.findall(r"\bP[A-F][0-7]\b", header))


def test_the_hal_uses_no_pin_the_launchpad_has_taken():
    pins = _hal_pins()
    assert {"PB6", "PD0", "PA0", "PA1"} <= pins  # the plan is read: PWM, SSI1, UART0
    assert not {p: TAKEN[p] for p in pins & set(TAKEN)}


def test_every_tie_between_two_hal_pins_is_one_the_readme_says_to_remove():
    pins = _hal_pins()
    readme = (firmware_directory() / "README.md").read_text("utf-8")
    joined = [resistor for tie, resistor in TIES.items() if tie <= pins]
    assert joined == ["R9"]  # the knee's PWM (PB6) and the roll encoder's SSI1 clock (PD0)
    for resistor in joined:
        assert re.search(rf"remove\b[^.]*\b{resistor}\b", readme, re.IGNORECASE), resistor
