from adaptleg.analysis.metric_labels import metric_label


def test_a_metric_key_reads_as_words_with_its_unit():
    assert metric_label("knee.max_abs_position_error", "deg") == "knee: max |position error| [deg]"
    assert metric_label("force.rms_error", "N") == "force: RMS error [N]"
    assert metric_label("current.max_abs", "A") == "max |current| [A]"
    assert metric_label("max_abs_actuator_force", "N") == "max |actuator force| [N]"
    assert metric_label("run.diverged") == "run: diverged [-]"


def test_the_metrics_table_prints_a_list_of_numbers_and_a_list_of_lines():
    """θ's list prints its numbers, a hardware run's fault list its lines (it raised on them)."""
    from adaptleg.analysis.metrics_table import metrics_table
    from adaptleg.simulation.run import Metric

    class _Run:
        metrics = {"theta_final": Metric([1.23456, -2.0], ""),
                   "hardware.fault_list": Metric(["knee: encoder_stuck, stopped at tick 1000"], "")}

    table = metrics_table(_Run())
    assert "[1.235, -2]" in table and "[knee: encoder_stuck, stopped at tick 1000]" in table
