"""An independent implementation of the COCO keypoint metric, for cross-checking.

gst-pose-eval's metric (tools/coco_eval.cpp) reproduces pycocotools'
COCOeval(iouType='keypoints'). This module computes the same ten numbers from
the metric's published definition (docs/ACCURACY.md, "The metric"), written
separately in plain Python with no numpy, so that a mistake in one is not
repeated in the other. test_coco_cross_check.py runs both on the same files.

The definition, as implemented here:
  * images: every image of the ground truth; categories: every category.
  * a ground-truth person is ignored when it is a crowd region or has
    num_keypoints == 0, and, per area range, when its area lies outside it;
  * a result's area is the box of all its keypoints (placeholders included);
  * per image and category, results sorted by score (stable), the first 20 kept;
  * OKS with the 17 COCO sigmas and the ground truth's area as scale; a ground
    truth with no labelled keypoint is compared by each result keypoint's
    distance outside its box doubled on every side;
  * greedy matching per OKS threshold .50:.05:.95: best OKS first among the
    not-ignored ground truth, crowd ground truth matchable many times, a match
    to an ignored ground truth ignored, unmatched results outside the area range
    ignored;
  * precision at 101 recall points (interpolated from the right), recall at the
    end; AP/AR = mean over the (threshold, recall point, category) entries that
    exist.
"""

import json
import math

SIGMAS = [.26, .25, .25, .35, .35, .79, .79, .72, .72, .62, .62, 1.07, 1.07, .87, .87, .89, .89]
SIGMAS = [s / 10.0 for s in SIGMAS]
EPS = 2.220446049250313e-16  # the spacing of 1.0 in doubles
AREAS = [("all", 0.0, 1e5 ** 2), ("medium", 32.0 ** 2, 96.0 ** 2), ("large", 96.0 ** 2, 1e5 ** 2)]
MAX_DETS = 20


def even_steps(start, stop, num):
    """num evenly spaced values, start + i * step, the last one exactly stop."""
    step = (stop - start) / (num - 1)
    values = [start + i * step for i in range(num)]
    values[-1] = stop
    return values


OKS_THRESHOLDS = even_steps(0.5, 0.95, 10)
RECALL_POINTS = even_steps(0.0, 1.0, 101)


def stable_order_by_score(items):
    """Indices sorted by descending score, ties kept in input order."""
    return sorted(range(len(items)), key=lambda i: -items[i]["score"])


def result_area(keypoints):
    xs, ys = keypoints[0::3], keypoints[1::3]
    return (max(xs) - min(xs)) * (max(ys) - min(ys))


def oks(det, gt):
    gx, gy, gv = gt["keypoints"][0::3], gt["keypoints"][1::3], gt["keypoints"][2::3]
    dx_, dy_ = det["keypoints"][0::3], det["keypoints"][1::3]
    labelled = [v > 0 for v in gv]
    bx, by, bw, bh = gt["bbox"]
    lo_x, hi_x, lo_y, hi_y = bx - bw, bx + 2 * bw, by - bh, by + 2 * bh
    terms = []
    for k, sigma in enumerate(SIGMAS):
        if any(labelled):
            if not labelled[k]:
                continue
            ddx, ddy = dx_[k] - gx[k], dy_[k] - gy[k]
        else:
            ddx = max(0.0, lo_x - dx_[k]) + max(0.0, dx_[k] - hi_x)
            ddy = max(0.0, lo_y - dy_[k]) + max(0.0, dy_[k] - hi_y)
        var = (2 * sigma) ** 2
        terms.append(math.exp(-((ddx * ddx + ddy * ddy) / var / (gt["area"] + EPS) / 2)))
    return sum(terms) / len(terms)


def match_image(gts, dets, lo, hi):
    """Per-threshold matches of one image and category in one area range."""
    ignored = [1 if (g["_crowd_or_empty"] or g["area"] < lo or g["area"] > hi) else 0 for g in gts]
    # Not-ignored ground truth first (stable), as the matching's early exit needs.
    g_order = sorted(range(len(gts)), key=lambda j: ignored[j])
    gts = [gts[j] for j in g_order]
    ignored = [ignored[j] for j in g_order]
    dets = [dets[i] for i in stable_order_by_score(dets)][:MAX_DETS]
    table = [[oks(d, g) for g in gts] for d in dets]
    matched_det, ignored_det = [], []
    for t in OKS_THRESHOLDS:
        gt_taken = [False] * len(gts)
        d_match, d_ign = [], []
        for i, d in enumerate(dets):
            best, m = min(t, 1 - 1e-10), -1
            for j, g in enumerate(gts):
                if gt_taken[j] and not g["iscrowd"]:
                    continue
                if m > -1 and ignored[m] == 0 and ignored[j] == 1:
                    break
                if table[i][j] < best:
                    continue
                best, m = table[i][j], j
            if m == -1:
                d_match.append(False)
                d_ign.append(d["area"] < lo or d["area"] > hi)
                continue
            gt_taken[m] = True
            d_match.append(True)
            d_ign.append(ignored[m] == 1)
        matched_det.append(d_match)
        ignored_det.append(d_ign)
    return {
        "scores": [d["score"] for d in dets],
        "matched": matched_det,
        "ignored": ignored_det,
        "scored_gt": ignored.count(0),
    }


def evaluate(dataset, results):
    """The ten numbers of the COCO keypoint summary, in its order."""
    images = sorted({im["id"] for im in dataset["images"]})
    categories = sorted({c["id"] for c in dataset["categories"]})
    gts, dets = {}, {}
    for a in dataset["annotations"]:
        g = dict(a)
        g["_crowd_or_empty"] = bool(a.get("iscrowd", 0)) or a["num_keypoints"] == 0
        g["iscrowd"] = bool(a.get("iscrowd", 0))
        gts.setdefault((a["image_id"], a["category_id"]), []).append(g)
    for r in results:
        d = dict(r)
        d["area"] = result_area(r["keypoints"])
        dets.setdefault((r["image_id"], r["category_id"]), []).append(d)

    T, R, K, A = len(OKS_THRESHOLDS), len(RECALL_POINTS), len(categories), len(AREAS)
    precision = [[[[-1.0] * A for _ in range(K)] for _ in range(R)] for _ in range(T)]
    recall = [[[-1.0] * A for _ in range(K)] for _ in range(T)]
    for k, cat in enumerate(categories):
        for a, (_, lo, hi) in enumerate(AREAS):
            per_image = []
            for im in images:
                g, d = gts.get((im, cat), []), dets.get((im, cat), [])
                if g or d:
                    per_image.append(match_image(g, d, lo, hi))
            if not per_image:
                continue
            scored_gt = sum(e["scored_gt"] for e in per_image)
            if scored_gt == 0:
                continue
            scores = [s for e in per_image for s in e["scores"]]
            order = sorted(range(len(scores)), key=lambda i: -scores[i])
            for t in range(T):
                matched = [m for e in per_image for m in e["matched"][t]]
                ign = [x for e in per_image for x in e["ignored"][t]]
                tp = fp = 0
                rc, pr = [], []
                for i in order:
                    if ign[i]:
                        tp_i, fp_i = 0, 0
                    else:
                        tp_i, fp_i = (1, 0) if matched[i] else (0, 1)
                    tp += tp_i
                    fp += fp_i
                    rc.append(tp / scored_gt)
                    pr.append(tp / (fp + tp + EPS))
                recall[t][k][a] = rc[-1] if rc else 0.0
                for i in range(len(pr) - 1, 0, -1):
                    pr[i - 1] = max(pr[i - 1], pr[i])
                for r, point in enumerate(RECALL_POINTS):
                    first = next((i for i, v in enumerate(rc) if v >= point), None)
                    if first is None:
                        # This point and every higher one stay at 0.
                        for rr in range(r, R):
                            precision[t][rr][k][a] = 0.0
                        break
                    precision[t][r][k][a] = pr[first]

    def mean_of(values):
        present = [v for v in values if v > -1]
        return sum(present) / len(present) if present else -1.0

    def ap(thr=None, area="all"):
        a = [x[0] for x in AREAS].index(area)
        ts = [i for i, t in enumerate(OKS_THRESHOLDS) if thr is None or t == thr]
        return mean_of([precision[t][r][k][a] for t in ts for r in range(R) for k in range(K)])

    def ar(thr=None, area="all"):
        a = [x[0] for x in AREAS].index(area)
        ts = [i for i, t in enumerate(OKS_THRESHOLDS) if thr is None or t == thr]
        return mean_of([recall[t][k][a] for t in ts for k in range(K)])

    return [ap(), ap(0.5), ap(0.75), ap(area="medium"), ap(area="large"),
            ar(), ar(0.5), ar(0.75), ar(area="medium"), ar(area="large")]


def evaluate_files(annotations_path, results_path):
    with open(annotations_path) as f:
        dataset = json.load(f)
    with open(results_path) as f:
        results = json.load(f)
    return evaluate(dataset, results)


if __name__ == "__main__":
    import sys
    for v in evaluate_files(sys.argv[1], sys.argv[2]):
        print(repr(v))
