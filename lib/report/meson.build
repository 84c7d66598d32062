# lib/report: the campaign as an engineer reads it, as text and as one HTML
# page with its SVG pictures.  Sees model (the matches it explains), plot
# (its pictures are railplot's figures, plot_model.h), signal and core.
rail_report_src = files('report.c', 'report_html.c', 'report_fig.c')
rail_report_part = static_library('rail_report', rail_report_src,
  include_directories : [rail_layer_inc['report'], rail_layer_inc['plot'],
    rail_layer_inc['model'],
    rail_layer_inc['signal'], rail_layer_inc['core'], config_inc],
  dependencies : [m_dep], pic : true)
