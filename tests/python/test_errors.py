"""Bad input from Python is zoo's one-line message as a zoo.Error (or Python's
IndexError / TypeError where Python has one), naming the file or key."""

import pytest
import torch

import zoo
from conftest import SAMPLE, SOURCE


def one_line(error):
    text = str(error.value)
    assert "\n" not in text, text
    return text


def test_bad_paths(tmp_path):
    with pytest.raises(zoo.Error) as e:
        zoo.Dataset(tmp_path / "missing.toml")
    assert "missing.toml" in one_line(e)
    with pytest.raises(zoo.Error) as e:
        zoo.load_model(tmp_path / "nope.toml")
    assert "nope.toml" in one_line(e)
    with pytest.raises(zoo.Error) as e:
        zoo.load_model(f"{SOURCE}/configs/models/vlstm.toml", checkpoint=str(tmp_path / "x.pt"))
    assert "x.pt" in one_line(e)
    data = tmp_path / "data.toml"
    data.write_text('[dataset]\nname = "x"\nformat = "ngsim"\nfiles = ["absent.csv"]\n')
    with pytest.raises(zoo.Error) as e:
        zoo.Dataset(data)
    assert "absent.csv" in one_line(e)


def test_bad_keys(tmp_path):
    model = tmp_path / "m.toml"
    model.write_text(f"extends = '{SOURCE}/configs/models/vlstm.toml'\n[model]\nhiden = 8\n")
    with pytest.raises(zoo.Error) as e:
        zoo.load_model(model)
    assert "hiden" in one_line(e)
    with pytest.raises(zoo.Error) as e:
        zoo.Dataset(SAMPLE, overrides=["dataset.windows.strid=3"])
    assert "strid" in one_line(e)
    with pytest.raises(zoo.Error) as e:
        zoo.Dataset(SAMPLE, overrides=["dataset.windows.stride=-3"])
    assert "stride" in one_line(e)
    config = zoo.Config(f"{SOURCE}/configs/models/vlstm.toml")
    with pytest.raises(zoo.Error) as e:
        config.set("model.bad key", 1)
    one_line(e)
    with pytest.raises(TypeError):
        config.set("model.embedding", object())
    with pytest.raises(zoo.Error) as e:
        zoo.Config(f"{SOURCE}/configs/models/vlstm.toml", profile="no-such-profile")
    assert "no-such-profile" in one_line(e)


def test_bad_arguments(test_split):
    with pytest.raises(zoo.Error) as e:
        test_split.split("training")
    assert "training" in one_line(e)
    with pytest.raises(zoo.Error) as e:
        test_split.split("train", max_windows=-1)
    assert "max_windows" in one_line(e)
    with pytest.raises(IndexError):
        test_split[len(test_split)]
    with pytest.raises(IndexError):
        test_split.batch([0, len(test_split)])
    with pytest.raises(IndexError):
        test_split.batch([-len(test_split) - 1])
    with pytest.raises(zoo.Error):
        test_split.batches(0)
    with pytest.raises(zoo.Error) as e:
        zoo.load_model(f"{SOURCE}/configs/models/cv.toml", device="tpu")
    assert "tpu" in one_line(e)
    with pytest.raises(zoo.Error):
        zoo.Evaluation(miss_threshold=0)
    with pytest.raises(zoo.Error):
        zoo.Evaluation(horizons=[0, 10])
    with pytest.raises(AttributeError):
        zoo.Batch(histroy=torch.zeros(1, 9, 30, 4))
    with pytest.raises(TypeError) as e:
        zoo.Batch(history=[[0.0]])
    assert "history: expected a torch.Tensor or None, got list" in str(e.value)
    batch = test_split.batch([0, 1])
    batch.future = batch.future[:, :, :10]  # changed after it was built
    with pytest.raises(zoo.Error) as e:
        zoo.load_model(f"{SOURCE}/configs/models/cv.toml").predict(batch)
    assert "future" in one_line(e)
    with pytest.raises(zoo.Error):
        zoo.evaluate(zoo.load_model(f"{SOURCE}/configs/models/cv.toml"), test_split.split("all"))
