"""The sphinx-gallery scraper of touchdown's figures: matplotlib Figures built without pyplot, which the stock
matplotlib scraper (it reads pyplot's figure manager) does not see."""


def figures(block, block_vars, gallery_conf):
    """Save the matplotlib Figures a block left in the example's namespace (once each); return their rST."""
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    # A saved figure is marked on itself. A set of id()s in gallery_conf skipped a new figure that took the id of an
    # earlier example's collected one (the trade example's figure went missing so, now and then), and the figures
    # themselves cannot be kept there: Sphinx pickles gallery_conf with its environment.
    paths = []
    for value in list(block_vars["example_globals"].values()):
        if isinstance(value, Figure) and not getattr(value, "_touchdown_scraped", False):
            value._touchdown_scraped = True
            path = next(block_vars["image_path_iterator"])
            value.savefig(path, dpi=90)
            paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])
