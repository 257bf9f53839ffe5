#!/usr/bin/python3
"""The alternative a researcher would pick for the baselines: scikit-learn.

Runs LR-L1 (liblinear) with C chosen by inner stratified 5-fold CV (AUC) over
the same grid (2^-10..2^6), features standardised on the training side, on the
same participant features and splits that screener-lab wrote:

  screener-lab features --corpus DIR --encoder lexical --out F.csv --splits-out S.json
  baselines_sklearn.py F.csv S.json

Prints mean +/- sd AUC over splits and the CPU seconds of the fitting, to set
against `screener-lab baselines --encoders lexical --classifiers lr_l1`.
Needs Debian's python3-sklearn (a benchmark dependency, not the product's).
"""
import csv
import json
import statistics
import sys
import time

import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.metrics import roc_auc_score
from sklearn.model_selection import GridSearchCV, StratifiedKFold
from sklearn.preprocessing import StandardScaler


def main() -> int:
    features, splits_path = sys.argv[1], sys.argv[2]
    with open(features, encoding="utf-8") as f:
        rows = list(csv.reader(f))
    ids = [r[0] for r in rows[1:]]
    y = np.array([1 if r[1] == "MCI" else 0 for r in rows[1:]])
    x = np.array([[float(v) for v in r[2:]] for r in rows[1:]])
    index = {p: i for i, p in enumerate(ids)}
    with open(splits_path, encoding="utf-8") as f:
        splits = json.load(f)["splits"]
    grid = {"C": [2.0**k for k in range(-10, 7)]}
    aucs = []
    t0 = time.process_time()
    for k, split in enumerate(splits):
        tr = [index[p] for p in split["train"]]
        te = [index[p] for p in split["test"]]
        scaler = StandardScaler().fit(x[tr])
        model = GridSearchCV(
            LogisticRegression(penalty="l1", solver="liblinear", tol=1e-4),
            grid,
            scoring="roc_auc",
            cv=StratifiedKFold(5, shuffle=True, random_state=k),
        ).fit(scaler.transform(x[tr]), y[tr])
        p = model.predict_proba(scaler.transform(x[te]))[:, 1]
        aucs.append(roc_auc_score(y[te], p))
    secs = time.process_time() - t0
    print(f"sklearn lr_l1: AUC {statistics.mean(aucs):.3f} +/- {statistics.stdev(aucs):.3f} "
          f"over {len(aucs)} splits, {secs:.2f} s CPU")
    return 0


if __name__ == "__main__":
    sys.exit(main())
