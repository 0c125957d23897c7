"""The sphinx-gallery scraper of touchdown's figures: matplotlib Figures built without pyplot, which the stock
matplotlib scraper (it reads pyplot's figure manager) does not see."""


def figures(block, block_vars, gallery_conf):
    """Save the matplotlib Figures a block left in the example's namespace (once each); return their rST."""
    from matplotlib.figure import Figure
    from sphinx_gallery.scrapers import figure_rst

    seen = gallery_conf.setdefault("_touchdown_saved", set())
    paths = []
    for value in list(block_vars["example_globals"].values()):
        if isinstance(value, Figure) and id(value) not in seen:
            seen.add(id(value))
            path = next(block_vars["image_path_iterator"])
            value.savefig(path, dpi=90)
            paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])
