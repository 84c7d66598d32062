tool_deps = {
  'railwelch' : [rail_signal_dep, rail_store_dep],
  'railpeaks' : [rail_signal_dep, rail_store_dep],
  'railmatch' : [rail_model_dep, rail_store_dep],
  'railfit'   : [rail_model_dep, rail_store_dep],
  'railmodel' : [rail_model_dep],
  'railsynth' : [rail_synth_dep],
  'railplot'  : [rail_plot_dep, rail_store_dep],
  'railstore' : [rail_store_dep],
  'railreport' : [rail_report_dep, rail_store_dep],
}
tools = {}
foreach name, deps : tool_deps
  tools += { name : executable(name, [name + '.c', 'cli.c'],
    dependencies : deps + [threads_dep], install : true) }
endforeach
