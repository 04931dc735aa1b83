"""Models from Python: a Python training loop through zoo's loss (autograd
across), plugin models predicting, checkpoints the CLI reads, zoo check."""

import pytest
import torch

import zoo
from conftest import SAMPLE, SOURCE, write_tiny_vlstm, zoo_cli, zoo_cli_json


def mean_loss(model, batches):
    with torch.no_grad():
        return sum(model.loss(b)["total"].item() for b in batches) / len(batches)


def test_a_python_training_loop_lowers_vlstms_loss(tmp_path):
    torch.manual_seed(0)
    train = zoo.Dataset(SAMPLE, split="train", max_windows=256)
    model = zoo.load_model(write_tiny_vlstm(tmp_path), dataset=train)
    assert model.trainable and model.parameters()
    batches = list(train.batches(32))
    before = mean_loss(model, batches)
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-2)
    model.train()
    for epoch in range(3):
        for batch in batches:
            optimiser.zero_grad()
            loss = model.loss(batch)["total"]
            assert loss.requires_grad  # autograd reaches Python
            loss.backward()
            optimiser.step()
    assert all(p.grad is not None for p in model.parameters())
    after = mean_loss(model, batches)
    assert after < 0.8 * before, (before, after)

    # Saved from Python, scored by zoo eval: the numbers zoo.evaluate gives.
    model.eval()
    checkpoint = tmp_path / "python.pt"
    model.save(checkpoint)  # a pathlib.Path, as any path argument
    config = write_tiny_vlstm(tmp_path)
    test = train.split("test")
    cli = zoo_cli_json("eval", config, "--data", SAMPLE, "--checkpoint", checkpoint)
    assert zoo.evaluate(model, test) == cli
    reloaded = zoo.load_model(config, dataset=test, checkpoint=checkpoint)
    assert zoo.evaluate(reloaded, test) == cli


def test_a_plugin_model_predicts_from_python(test_split):
    plugins = {p["name"]: p for p in zoo.plugins()}
    assert "giraffe" in plugins
    assert {"kind": "model", "name": "giraffe"} in plugins["giraffe"]["components"]
    config = zoo.Config(f"{SOURCE}/configs/models/giraffe.toml")
    for key, value in (("hidden", 8), ("embedding", 8), ("latent", 8), ("decoder_hidden", 8)):
        config.set(f"model.{key}", value)
    model = zoo.load_model(config, dataset=test_split, seed=3)
    assert model.name == "giraffe"
    batch = test_split.batch(list(range(4)))
    p = model.predict(batch)
    p.validate(batch)
    assert p.modes.shape == (4, 9, 3, 50, 2) and p.mode_prob.shape == (4, 9, 3)
    assert torch.allclose(p.mode_prob.sum(-1)[batch.agent_mask], torch.ones(1), atol=1e-5)
    # The same seed builds the same model.
    again = zoo.load_model(config, dataset=test_split, seed=3).predict(batch)
    assert torch.equal(again.point, p.point)


def test_zoo_check_of_a_model():
    model = zoo.load_model(f"{SOURCE}/configs/models/cv.toml")
    report = zoo.check(model)
    assert report.passed, report.summary
    assert "causality" in report.summary and "properties passed" in report.summary


def test_zoo_evaluate_leaves_pythons_state_as_it_was(test_split, tmp_path):
    model = zoo.load_model(write_tiny_vlstm(tmp_path), dataset=test_split)
    model.train()
    torch.manual_seed(5)
    expected = torch.rand(3)
    torch.manual_seed(5)
    zoo.evaluate(model, test_split)  # seeds torch per batch inside
    assert torch.equal(torch.rand(3), expected)
    assert model.training  # the training mode it had
    with pytest.raises(zoo.Error) as e:  # a subset is not what zoo eval scores
        zoo.evaluate(model, test_split.split("test", max_windows=10))
    assert "subset of 10 windows" in str(e.value)


def test_configs_are_not_shared_with_what_they_build(tmp_path):
    config = zoo.Config(write_tiny_vlstm(tmp_path))
    model = zoo.load_model(config, overrides=["model.embedding=4"])
    assert config.get("model.embedding") == 8  # the caller's config as it was
    assert model.config.get("model.embedding") == 4
    model.config.set("model.embedding", 2)  # a copy: the model's own stays
    assert model.config.get("model.embedding") == 4


def test_a_runs_config_toml_opens_as_model_and_dataset(tmp_path):
    run = tmp_path / "run"  # config.toml beside the checkpoint: both configs in one file
    zoo_cli("train", write_tiny_vlstm(tmp_path), "--data", SAMPLE, "--out", run,
            "--set", "train.epochs=1", "--set", "train.max_windows=32")
    both = run / "config.toml"
    test = zoo.Dataset(both, split="test")
    assert len(test) == len(zoo.Dataset(SAMPLE, split="test"))
    model = zoo.load_model(both, dataset=test, checkpoint=run / "checkpoint" / "best.pt")
    assert model.name == "vlstm"
