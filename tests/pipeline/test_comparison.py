"""Mode comparisons that count every episode, on hand-made tables with failures in both modes."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from hri_pipeline.pipeline.comparison import cheap_failure_warning, compare_modes, mcnemar_exact, oracle_share


def table(rows):
    """(episode, mode, duration_s, success) rows."""
    return pd.DataFrame(rows, columns=["episode", "mode", "duration_s", "success"])


HAND_MADE = table([
    (0, "greedy", 10.0, True), (0, "refined", 9.0, True),
    (1, "greedy", 10.0, True), (1, "refined", 8.0, True),
    (2, "greedy", 12.0, True), (2, "refined", 3.0, False),   # refined fails fast: it must not look faster
    (3, "greedy", 2.0, False), (3, "refined", 9.0, True),    # greedy fails
    (4, "greedy", 10.0, True), (4, "refined", 4.0, False),
    (5, "greedy", 1.0, False), (5, "refined", 1.5, False),   # both fail
])


def test_success_rates_and_exact_mcnemar_on_the_discordant_pairs():
    c = compare_modes(HAND_MADE, "greedy", "refined", retry_penalty_s=20.0)
    assert c.n == 6
    assert c.success_baseline == pytest.approx(4 / 6) and c.success_mode == pytest.approx(3 / 6)
    assert (c.only_baseline_succeeded, c.only_mode_succeeded) == (2, 1)
    assert c.mcnemar_p == pytest.approx(1.0)  # 2 vs 1 discordant: P(X <= 1 | n=3) * 2 = 1
    assert mcnemar_exact(10, 0) == pytest.approx(2 * 0.5 ** 10)
    assert mcnemar_exact(0, 0) == 1.0


def test_paired_figure_covers_only_the_episodes_both_succeeded_and_says_how_many():
    c = compare_modes(HAND_MADE, "greedy", "refined", retry_penalty_s=20.0)
    assert c.n_paired == 2
    assert (c.t_baseline_s, c.t_mode_s) == (10.0, 8.5)
    assert c.improvement == pytest.approx(1 - np.mean([0.9, 0.8]))
    assert c.p_value == pytest.approx(stats.ttest_rel([9.0, 8.0], [10.0, 10.0]).pvalue)


def test_all_episodes_figure_charges_each_failure_its_time_plus_the_retry_penalty():
    c = compare_modes(HAND_MADE, "greedy", "refined", retry_penalty_s=20.0)
    greedy = np.array([10.0, 10.0, 12.0, 2.0 + 20, 10.0, 1.0 + 20])
    refined = np.array([9.0, 8.0, 3.0 + 20, 9.0, 4.0 + 20, 1.5 + 20])
    assert c.all_t_baseline_s == pytest.approx(greedy.mean()) and c.all_t_mode_s == pytest.approx(refined.mean())
    assert c.all_improvement == pytest.approx(1 - np.mean(refined / greedy))
    assert c.all_p_value == pytest.approx(stats.ttest_rel(refined, greedy).pvalue)
    # refined is faster where both succeed, yet slower counting its failures
    assert c.improvement > 0 > c.all_improvement


def test_a_retry_penalty_must_be_positive():
    with pytest.raises(ValueError, match="retry_penalty_s"):
        compare_modes(HAND_MADE, "greedy", "refined", retry_penalty_s=0.0)


def test_a_retry_penalty_shorter_than_a_completed_episode_is_warned_about():
    # refined's completed episodes last 8.67 s on average, greedy's 10.5 s
    warning = cheap_failure_warning(HAND_MADE, retry_penalty_s=10.0)
    assert warning is not None and "retry_penalty_s (10 s)" in warning and "greedy: 10.5 s" in warning
    assert cheap_failure_warning(HAND_MADE, retry_penalty_s=10.5) is None


def test_oracle_share_is_the_ratio_of_summed_gains_with_a_bootstrap_interval():
    t_b, t_m, t_o = np.array([10.0, 12.0, 9.0, 11.0]), np.array([9.0, 10.0, 8.5, 10.0]), np.array([8.0, 10.0, 8.0, 9.0])
    share = oracle_share(t_b, t_m, t_o, np.random.default_rng(0), samples=500)
    assert share.n == 4 and share.share == pytest.approx(4.5 / 7.0)
    assert share.low <= share.share <= share.high and 0.4 < share.low and share.high <= 1.0
    assert np.isnan(oracle_share([], [], [], np.random.default_rng(0)).share)
