test('plot_files', python, args : files('plot_files.py'),
  depends : tools['railplot'], env : test_env, protocol : 'tap',
  suite : ['cli', 'plot'], timeout : 120)
test('plot_size_log', python, args : files('plot_size_log.py'),
  depends : tools['railplot'], env : test_env, protocol : 'tap',
  suite : ['cli', 'plot'], timeout : 120)
test('plot_campaign', python, args : files('plot_campaign.py'),
  depends : [tools['railplot'], tools['railwelch'], tools['railpeaks'],
    tools['railmatch'], tools['railsynth'], tools['railstore']],
  env : test_env,
  protocol : 'tap', suite : ['scipy', 'plot'], timeout : 300)
test('plot_mode', python, args : files('plot_mode.py'),
  depends : tools['railplot'], env : test_env, protocol : 'tap',
  suite : ['cli', 'plot'])
test('plot_units', python, args : files('plot_units.py'),
  depends : [tools['railplot'], tools['railreport'], tools['railstore'],
    tools['railwelch'], tools['railpeaks'], tools['railmatch'],
    tools['railsynth']],
  env : test_env, protocol : 'tap', suite : ['cli', 'plot'], timeout : 300)
test('plot_grid_range', python, args : files('plot_grid_range.py'),
  depends : [tools['railplot']],
  env : test_env, protocol : 'tap', suite : ['cli', 'plot'], timeout : 120)
test('plot_empty_range', python, args : files('plot_empty_range.py'),
  depends : [tools['railplot']],
  env : test_env, protocol : 'tap', suite : ['cli', 'plot'], timeout : 120)
test('plot_ticks', python, args : files('plot_ticks.py'),
  depends : [tools['railplot'], tools['railsynth'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch']],
  env : test_env, protocol : 'tap', suite : ['cli', 'plot'], timeout : 300)
test('plot_curve_styles', python, args : files('plot_curve_styles.py'),
  depends : [tools['railplot']],
  env : test_env, protocol : 'tap', suite : ['cli', 'plot'], timeout : 120)
test('plot_legend_small', python, args : files('plot_legend_small.py'),
  depends : [tools['railplot'], tools['railsynth'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch']],
  env : test_env, protocol : 'tap', suite : ['cli', 'plot'], timeout : 300)
test('plot_tick_marks', python, args : files('plot_tick_marks.py'),
  depends : [tools['railplot'], tools['railsynth'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch']],
  env : test_env, protocol : 'tap', suite : ['cli', 'plot'], timeout : 300)
test('test_plot_labels', executable('test_plot_labels', 'test_plot_labels.c',
    dependencies : librail_dep, include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'plot'])
test('plot_titles', python, args : files('plot_titles.py'),
  depends : tools['railplot'], env : test_env, protocol : 'tap',
  suite : ['cli', 'plot'], timeout : 120)
test('plot_speed_labels', python, args : files('plot_speed_labels.py'),
  depends : [tools['railplot'], tools['railwelch'], tools['railpeaks'],
    tools['railmatch'], tools['railsynth'], tools['railstore']],
  env : test_env, protocol : 'tap', suite : ['scipy', 'plot'],
  timeout : 300)
test('test_figure', executable('test_figure', 'test_figure.c',
    dependencies : librail_dep, include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'plot'])
test('test_plot_threads', executable('test_plot_threads',
    'test_plot_threads.c', dependencies : [librail_dep, threads_dep],
    include_directories : include_directories('..')),
  env : ['LSAN_OPTIONS=print_suppressions=0:suppressions='
    + meson.current_source_dir() / 'lsan.supp'],
  protocol : 'tap', suite : ['unit', 'plot'], timeout : 120)
test('plot_waterfall_seams', python, args : files('plot_waterfall_seams.py'),
  depends : tools['railplot'], env : test_env, protocol : 'tap',
  suite : ['scipy', 'plot'], timeout : 120)
test('plot_waterfall_image', python, args : files('plot_waterfall_image.py'),
  depends : tools['railplot'], env : test_env, protocol : 'tap',
  suite : ['cli', 'plot'], timeout : 120)
test('test_plot_model', executable('test_plot_model', 'test_plot_model.c',
    dependencies : librail_dep, include_directories : include_directories('..')),
  env : ['LSAN_OPTIONS=print_suppressions=0:suppressions='
    + meson.current_source_dir() / 'lsan.supp'],
  protocol : 'tap', suite : ['unit', 'plot'])
# The pictures when each allocation fails in turn (the reviewer's finding:
# a legend entry without its text); the allocator wrapped at link time.
test('test_plot_oom', executable('test_plot_oom', 'test_plot_oom.c',
    dependencies : librail_dep, include_directories : include_directories('..'),
    link_args : ['-Wl,--wrap=malloc', '-Wl,--wrap=calloc',
      '-Wl,--wrap=realloc', '-Wl,--wrap=strdup']),
  protocol : 'tap', suite : ['unit', 'plot'], timeout : 120)
test('plot_ranges', python, args : files('plot_ranges.py'),
  depends : tools['railplot'], env : test_env, protocol : 'tap',
  suite : ['cli', 'plot'])
# A picture's temporary file removed when it cannot be opened (fopen
# wrapped at link time).
test('test_plot_tmpfile', executable('test_plot_tmpfile',
    'test_plot_tmpfile.c', dependencies : librail_dep,
    include_directories : include_directories('..'),
    link_args : ['-Wl,--wrap=fopen', '-Wl,--wrap=fopen64']),
  protocol : 'tap', suite : ['unit', 'plot'])
test('plot_legend_marks', python, args : files('plot_legend_marks.py'),
  depends : tools['railplot'], env : test_env, protocol : 'tap',
  suite : ['cli', 'plot'])
