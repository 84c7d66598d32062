# lib/plot: railplot's pictures on PLplot -- the panels (psd, xy, scatter,
# waterfall), legend, label placement, a campaign's median, PLplot's guard.
# Sees core.
rail_plot_src = files('plot.c', 'plot_draw.c', 'plot_legend.c',
  'plot_labels.c', 'plot_median.c', 'plot_psd.c', 'plot_xy.c',
  'plot_scatter.c', 'plot_waterfall.c', 'plot_output.c', 'plot_guard.c',
  'figure.c', 'fig_layout.c', 'fig_labels.c', 'fig_svg.c', 'fig_svg_axes.c',
  'fig_raster.c')
rail_plot_part = static_library('rail_plot', rail_plot_src,
  include_directories : [rail_layer_inc['plot'], rail_layer_inc['core'],
    config_inc],
  dependencies : [m_dep, plplot_dep, rsvg_dep, cairo_dep], pic : true)
