"""What both examples share: the case argument and the closing report."""
import deburr


def case_argument(case):
    """simulate()'s argument for --case: a built-in case's name, else a profile CSV."""
    return {"case": case} if case in deburr.CASES else {"profile": case}


def report(best_genes, case, evaluations, seconds):
    """The closing line: the best's score and the burr its pass removes and leaves."""
    result = deburr.simulate(best_genes, **case_argument(case))
    return (f"best score {result['score']:.6f}, burr removed {100 * result['removed_frac']:.1f}%, "
            f"max burr left {1e3 * result['max_burr_left']:.4f} mm "
            f"({evaluations} evaluations, {seconds:.1f} s)")
