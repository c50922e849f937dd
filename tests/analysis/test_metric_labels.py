from adaptleg.analysis.metric_labels import metric_label


def test_a_metric_key_reads_as_words_with_its_unit():
    assert metric_label("knee.max_abs_position_error", "deg") == "knee: max |position error| [deg]"
    assert metric_label("force.rms_error", "N") == "force: RMS error [N]"
    assert metric_label("current.max_abs", "A") == "max |current| [A]"
    assert metric_label("max_abs_actuator_force", "N") == "max |actuator force| [N]"
    assert metric_label("run.diverged") == "run: diverged [-]"
