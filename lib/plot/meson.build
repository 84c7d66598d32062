# lib/plot: the pictures -- the figure model (figure.c, its layout, label
# placement, the SVG drawing, PNG and PDF by librsvg) and railplot's
# panels on it (psd, xy, scatter, waterfall), a campaign's median.
# Sees model (a peak on a campaign's fixed wavelength, as the report
# calls it: wavelength.h), signal and core.
rail_plot_src = files('plot.c', 'plot_figure.c', 'plot_render.c',
  'plot_draw.c', 'plot_labels.c',
  'plot_median.c', 'plot_psd.c', 'plot_xy.c', 'plot_scatter.c',
  'plot_waterfall.c', 'plot_units.c', 'plot_range.c', 'plot_peakclass.c', 'figure.c',
  'fig_layout.c',
  'fig_labels.c', 'fig_svg.c', 'fig_svg_axes.c', 'fig_image.c',
  'fig_raster.c')
rail_plot_part = static_library('rail_plot', rail_plot_src,
  include_directories : [rail_layer_inc['plot'], rail_layer_inc['model'],
    rail_layer_inc['signal'], rail_layer_inc['core'],
    config_inc],
  dependencies : [m_dep, rsvg_dep, cairo_dep, zlib_dep], pic : true)
