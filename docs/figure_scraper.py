"""The sphinx-gallery scraper of touchdown's figures: matplotlib Figures built without pyplot, which the stock
matplotlib scraper (it reads pyplot's figure manager) does not see."""


def figures(block, block_vars, gallery_conf):
    """Save the matplotlib Figures a block left in the example's namespace (once each); return their rST."""
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    # The saved figures are kept, not their id()s: a figure of an earlier example, once collected, can leave its
    # id to a new figure, which an id set then skipped (the trade example's figure went missing so, now and then).
    saved = gallery_conf.setdefault("_touchdown_saved", [])
    paths = []
    for value in list(block_vars["example_globals"].values()):
        if isinstance(value, Figure) and not any(value is figure for figure in saved):
            saved.append(value)
            path = next(block_vars["image_path_iterator"])
            value.savefig(path, dpi=90)
            paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])
