"""IMR-Bench (Section V): the dataset, the metrics and the runner."""

from imr.bench.dataset import BenchTask, Dataset, DatasetError, GroundTruth, Tier, load_dataset

__all__ = ["BenchTask", "Dataset", "DatasetError", "GroundTruth", "Tier", "load_dataset"]
