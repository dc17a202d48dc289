"""TM fine datation (RO-MMT-TN-2180 §15): the table of §15.1 and its worked example, the bounds of the
header-vs-acquisition difference, the best elaboration dates of §15.2, all against a model of the
on-board clocks (CDMU date, TIME_DP, SEQUENCEUR_DP, timer B, TM building jitter)."""
from __future__ import annotations

import re

import numpy as np
import pytest

from fcp.algorithms.datation import (
    CYCLE_S,
    JITTER_MAX_S,
    PRECISION_LSB_S,
    acquisition_minus_header,
    acquisition_time,
    best_elaboration_time,
    change_cycle,
    elaboration_window,
    fine_obt,
    header_difference_bounds,
    header_time,
    sample_times,
    slow_parameter_changes,
    split_fine_obt,
)
from fcp.algorithms.errors import AlgorithmInputError

NS = 1e-9  # s: dates compared to the nanosecond (the seed prints 8 decimals)


class OnBoard:
    """The AOCMS clocks of RO-MMT-TN-2180 §15.1, cycle by cycle: the CDMU date advances by 0.125 s per
    8 Hz cycle; TIME_DP is read from it at the first cycle of each 1 Hz cycle; SEQUENCEUR_DP is
    TIME_DP at the first cycle and incremented by 0.125 s at the others; timer B is reset at
    each 1 Hz cycle and incremented at each 8 Hz cycle."""

    def __init__(self, cdmu_start: float):
        self.cdmu_start = cdmu_start

    def cdmu(self, n: int, k: int) -> float:  # 1 Hz cycle n (from 0), 8 Hz cycle k (1..8)
        return self.cdmu_start + n + (k - 1) * CYCLE_S

    def time_dp(self, n: int, k: int) -> float:
        return self.cdmu(n, 1)

    def sequenceur(self, n: int, k: int) -> float:
        value = self.time_dp(n, 1)
        for _ in range(2, k + 1):
            value += CYCLE_S
        return value

    def timer_b(self, n: int, k: int) -> float:
        return (k - 1) * CYCLE_S

    def header(self, n: int, built_in_cycle: int, jitter: float) -> float:
        """Header date of the packet of cycle n, built in 8 Hz cycle ``built_in_cycle`` of n+1."""
        return float(np.floor(self.time_dp(n + 1, 1))) + self.timer_b(n + 1, built_in_cycle) + jitter


# the table of RO-MMT-TN-2180 §15.1 (page 154), 1 Hz cycles n and n+1, 8 Hz cycles 1..8 and 1..2
SEED_CDMU = [5.16494082, 5.28994082, 5.41494082, 5.53994082, 5.66494082, 5.78994082, 5.91494082, 6.03994082,
             6.16494082, 6.28994082]
SEED_TIME_DP = [5.16494082] * 8 + [6.16494082] * 2
SEED_SEQUENCEUR = SEED_CDMU
SEED_TIMER_B = [0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 0, 0.125]
SEED_HEADER_AT_CYCLE_START = [5, 5.125, 5.25, 5.375, 5.5, 5.625, 5.75, 5.875, 6, 6.125]
CYCLES = [(0, k) for k in range(1, 9)] + [(1, 1), (1, 2)]


def test_the_clocks_reproduce_the_seed_table():
    board = OnBoard(5.16494082)
    assert [board.cdmu(n, k) for n, k in CYCLES] == pytest.approx(SEED_CDMU, abs=NS)
    assert [board.time_dp(n, k) for n, k in CYCLES] == pytest.approx(SEED_TIME_DP, abs=NS)
    assert [board.sequenceur(n, k) for n, k in CYCLES] == pytest.approx(SEED_SEQUENCEUR, abs=NS)
    assert [board.timer_b(n, k) for n, k in CYCLES] == SEED_TIMER_B
    # "date of TM packet header (if it was generated right at the start of the 8 Hz cycle)"
    headers = [header_time(board.time_dp(n, k), board.timer_b(n, k)) for n, k in CYCLES]
    assert headers == pytest.approx(SEED_HEADER_AT_CYCLE_START, abs=NS)


def test_acquisition_time_is_sequenceur_dp():
    """SEQUENCEUR_DP.CURRENT_FINE_OBT = TIME_DP.CURRENT_FINE_OBT + (k-1) * 0.125 s at the k-th cycle,
    + 0.875 s at the recopy (k = 8)."""
    board = OnBoard(5.16494082)
    for n, k in CYCLES:
        assert acquisition_time(board.time_dp(n, k), k) == pytest.approx(board.sequenceur(n, k), abs=NS)
        assert acquisition_time(board.time_dp(n, k), k) == pytest.approx(board.cdmu(n, k), abs=NS)
    assert acquisition_time(5.16494082, 8) - 5.16494082 == pytest.approx(0.875, abs=NS)


def test_cycle_zero_is_the_last_cycle_of_the_one_hz_cycle_before():
    """Seed slip (§15.1): k = 0 is the 8th cycle of cycle n-1, not a "9th" one (which would be
    cycle 1 of cycle n)."""
    board = OnBoard(5.16494082)
    assert acquisition_time(board.time_dp(1, 1), 0) == pytest.approx(board.cdmu(0, 8), abs=NS)
    seed_reading = board.time_dp(0, 1) + (9 - 1) * CYCLE_S  # a "9th" cycle of cycle n-1 ...
    assert seed_reading == pytest.approx(board.cdmu(1, 1), abs=NS)  # ... is cycle 1 of cycle n
    assert abs(seed_reading - acquisition_time(board.time_dp(1, 1), 0)) == pytest.approx(CYCLE_S, abs=NS)


def test_the_seed_worked_example_k8():
    """Packet of cycle n built after the start of the 2nd 8 Hz cycle of n+1 (header 6.125 + Δt):
    sample k = 8 was acquired -0.08505918 s - Δt from the header date."""
    board = OnBoard(5.16494082)
    for jitter in (0.0, 0.012, JITTER_MAX_S):
        header = board.header(0, built_in_cycle=2, jitter=jitter)
        assert header == pytest.approx(6.125 + jitter, abs=NS)
        by_dates = acquisition_time(board.time_dp(0, 8), 8) - header
        precision_next = board.time_dp(1, 1) - np.floor(board.time_dp(1, 1))
        by_formula = acquisition_minus_header(8, precision_next, board.timer_b(1, 2), jitter)
        assert by_dates == pytest.approx(by_formula, abs=NS)
        assert by_formula == pytest.approx(-0.08505918 - jitter, abs=NS)


def test_the_bounds_over_every_cycle_are_minus_2_05_to_0_875():
    low, high = header_difference_bounds()
    assert (low, high) == pytest.approx((-2.05, 0.875), abs=1e-12)
    # per cycle: -2.05 + k * 0.125 ... (k - 1) * 0.125
    for k in range(0, 9):
        assert header_difference_bounds(k) == pytest.approx((-2.05 + k * CYCLE_S, (k - 1) * CYCLE_S), abs=1e-12)
    assert header_difference_bounds(0)[0] == low and header_difference_bounds(8)[1] == high


@pytest.mark.slow
def test_the_bounds_hold_on_simulated_packets_and_are_approached():
    """Random CDMU dates, building cycles and jitters: every acquisition-minus-header difference
    lies within the bounds; the on-board extremes reach them."""
    rng = np.random.default_rng(15)
    lows, highs = [], []
    for _ in range(2000):
        board = OnBoard(float(rng.uniform(1.0e6, 2.0e6)))
        k = int(rng.integers(0, 9))
        built = int(rng.integers(1, 9))
        jitter = float(rng.uniform(0, JITTER_MAX_S))
        n = 1
        acquired = acquisition_time(board.time_dp(n, 1), k)  # k = 0: the last cycle of n - 1
        difference = acquired - board.header(n, built, jitter)
        low, high = header_difference_bounds(k)
        assert low - NS <= difference < high + NS
        precision_next = board.time_dp(n + 1, 1) % 1.0
        assert difference == pytest.approx(acquisition_minus_header(k, precision_next, board.timer_b(n + 1, built), jitter), abs=1e-7)
        lows.append(difference - header_difference_bounds()[0])
        highs.append(header_difference_bounds()[1] - difference)
    assert min(lows) > -NS and min(highs) > -NS
    # the extremes on board: PRECISION 0, built in the 8th cycle, 50 ms late, k = 0 ...
    board = OnBoard(1000.0)
    assert acquisition_time(board.time_dp(1, 1), 0) - board.header(1, 8, JITTER_MAX_S) == pytest.approx(-2.05, abs=NS)
    # ... and PRECISION one count short of 1 s, built at once in the 1st cycle, k = 8
    board = OnBoard(1000.0 + 65535 * PRECISION_LSB_S)
    assert acquisition_time(board.time_dp(1, 1), 8) - board.header(1, 1, 0.0) == pytest.approx(0.875 - PRECISION_LSB_S, abs=NS)


def test_fine_obt_from_nawd0500_and_nawd0501():
    coarse, precision = split_fine_obt(5.16494082)
    assert coarse == 5 and precision == round(0.16494082 * 2**16)
    assert fine_obt(coarse, precision) == pytest.approx(5.16494082, abs=PRECISION_LSB_S / 2)
    counts = np.array([0, 1, 65535])
    assert np.all(fine_obt(np.array([7, 7, 7]), counts) == 7 + counts / 65536.0)
    assert split_fine_obt(np.array([3.0, 4.5]))[1].tolist() == [0, 32768]
    with pytest.raises(AlgorithmInputError, match=re.escape("PRECISION (NAWD0501): expected counts of 2^-16 s, integer 0..65535, found 65536")):
        fine_obt(5, 65536)
    with pytest.raises(AlgorithmInputError, match=re.escape("COARSE_OBT (NAWD0500): expected whole seconds >= 0 (LSB 1 s), found 5.5")):
        fine_obt(5.5, 0)


def test_sample_times_date_each_of_the_eight_samples():
    t = np.array([100.25, 101.25])
    times = sample_times(t)
    assert times.shape == (2, 8)
    assert np.allclose(times[0], 100.25 + np.arange(8) * 0.125)
    assert np.all(np.diff(times.ravel()) > 0)
    assert sample_times(t, 1)[:, 0].tolist() == [101.125, 102.125]


def test_best_elaboration_dates():
    board = OnBoard(5.16494082)
    t = board.time_dp(0, 1)
    assert best_elaboration_time(t, 8) == pytest.approx(board.cdmu(0, 8), abs=NS)  # +0.875 s
    assert best_elaboration_time(t, 8, 8) == pytest.approx(board.cdmu(0, 8), abs=NS)
    assert best_elaboration_time(t, 1, 1) == pytest.approx(board.cdmu(0, 4), abs=NS)  # +0.375 s
    assert elaboration_window(t) == pytest.approx((t - 0.125, t + 0.875), abs=NS)
    # a 1 Hz parameter stored at 8 Hz, updated on board in cycle 3: dated by that cycle
    for cycle in range(1, 9):
        samples = np.where(np.arange(1, 9) >= cycle, 2.0, 1.0)
        assert change_cycle(samples, 1.0) == cycle
        assert best_elaboration_time(t, 1, 8, samples, 1.0) == pytest.approx(board.cdmu(0, cycle), abs=NS)
    assert change_cycle(np.ones(8), 1.0) is None
    with pytest.raises(AlgorithmInputError, match="did not change in this packet"):
        best_elaboration_time(t, 1, 8, np.ones(8), 1.0)
    with pytest.raises(AlgorithmInputError, match=re.escape("update_rate_hz: 8 or 1 Hz here")):
        best_elaboration_time(t, 0.25)


def test_slow_parameters_are_dated_from_the_first_packet_where_they_changed():
    """A 0.25 Hz parameter updated on board in cycle 6 of every 4th 1 Hz cycle: 8 Hz storage dates
    each update exactly; 1 Hz storage dates it at +0.375 s in the packet of the update."""
    board = OnBoard(1000.40000763)
    n = 20
    time_dp = np.array([board.time_dp(i, 1) for i in range(n)])
    value = np.zeros((n, 8))
    truth = []
    current = 0.0
    for i in range(n):
        for k in range(1, 9):
            if i % 4 == 2 and k == 6:
                current += 1.0
                truth.append((i, board.cdmu(i, k)))
            value[i, k - 1] = current
    packets, dates = slow_parameter_changes(time_dp, value, 0.25, 8)
    assert packets.tolist() == [i for i, _ in truth]
    assert dates == pytest.approx([d for _, d in truth], abs=NS)
    packets_1hz, dates_1hz = slow_parameter_changes(time_dp, value[:, -1], 0.25, 1)
    assert packets_1hz.tolist() == packets.tolist()
    assert dates_1hz == pytest.approx(time_dp[packets] + 0.375, abs=NS)
    with pytest.raises(AlgorithmInputError, match=re.escape("the packets span 2 s, not more than one update period (1/f = 4 s)")):
        slow_parameter_changes(time_dp[:3], value[:3], 0.25, 8)


def test_bad_cycles_and_delays_are_clear():
    with pytest.raises(AlgorithmInputError, match=re.escape("k: expected an 8 Hz cycle number 0..8 (k = 0: the last cycle of the 1 Hz cycle before), found 9")):
        acquisition_time(5.0, 9)
    with pytest.raises(AlgorithmInputError, match=re.escape("jitter_s: expected a TM building delay from 0 to 0.05 s, found 0.07")):
        acquisition_minus_header(8, 0.1, 0.125, 0.07)
    with pytest.raises(AlgorithmInputError, match=re.escape("timer_b_s: expected a multiple of 0.125 s from 0 to 0.875 s")):
        header_time(6.2, 0.1)
    with pytest.raises(AlgorithmInputError, match=re.escape("time_dp_fine_obt: expected finite on-board times in seconds, found nan")):
        acquisition_time(float("nan"), 1)
