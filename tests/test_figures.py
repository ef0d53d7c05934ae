"""Figures that must stay readable."""


def test_affordance_labels_clear_each_other_where_links_converge():
    """Fig. 6: four conditions linked to one skill put their labels apart (issue: '0.99' over
    '-.--' where links crossed)."""
    from tooluse_cli.report import _label_spot

    placed = []
    for yc in (6.0, 4.0, 2.0, 0.0):
        placed.append(_label_spot(placed, (0.02, yc), (0.8, 3.0)))
    for i, p in enumerate(placed):
        for q in placed[:i]:
            assert abs(p[0] - q[0]) >= 0.09 or abs(p[1] - q[1]) >= 0.3, (p, q)
