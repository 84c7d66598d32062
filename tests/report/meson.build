# What people read: tidy exports, railreport, campaign pictures.  The
# tests build a small campaign with known peaks (campaign.py).
report_env = test_env
report_env.append('PYTHONPATH', meson.current_source_dir())
test('export_tidy', python, args : files('export_tidy.py'), env : report_env,
  protocol : 'tap', suite : ['scipy', 'report'], timeout : 180,
  depends : [tools['railstore'], tools['railwelch'], tools['railpeaks'],
    tools['railmatch'], tools['railsynth']])
test('report_text', python, args : files('report_text.py'), env : report_env,
  protocol : 'tap', suite : ['scipy', 'report'], timeout : 180,
  depends : [tools['railreport'], tools['railstore'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch'], tools['railsynth']])
test('report_html', python, args : files('report_html.py'), env : report_env,
  protocol : 'tap', suite : ['scipy', 'report'], timeout : 600,
  depends : [tools['railreport'], tools['railstore'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch'], tools['railsynth']])
test('test_report', executable('test_report', 'test_report.c',
    dependencies : librail_dep),
  protocol : 'tap', suite : ['unit', 'report'])
test('report_kinds', python, args : files('report_kinds.py'), env : report_env,
  protocol : 'tap', suite : ['scipy', 'report'], timeout : 300,
  depends : [tools['railreport'], tools['railstore'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch'], tools['railsynth'],
    tools['railfit'], tools['railplot']])
test('report_edges', python, args : files('report_edges.py'), env : report_env,
  protocol : 'tap', suite : ['scipy', 'report'], timeout : 300,
  depends : [tools['railreport'], tools['railwelch'], tools['railpeaks'],
    tools['railmatch'], tools['railsynth'], tools['railplot']])
test('report_names', python, args : files('report_names.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 120, depends : [tools['railreport']])
test('report_yrange', python, args : files('report_yrange.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 120, depends : [tools['railreport']])
test('export_injection', python, args : files('export_injection.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 120, depends : [tools['railstore'], tools['railwelch'],
    tools['railsynth']])
test('report_bidi', python, args : files('report_bidi.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 300, depends : [tools['railreport'], tools['railstore'],
    tools['railwelch'], tools['railpeaks'], tools['railmatch'],
    tools['railsynth']])
test('report_latin1', python, args : files('report_latin1.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 300, depends : [tools['railreport'], tools['railstore'],
    tools['railwelch'], tools['railpeaks'], tools['railmatch'],
    tools['railsynth']])
test('report_dupes', python, args : files('report_dupes.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 180, depends : [tools['railreport'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch'], tools['railsynth'],
    tools['railfit']])
test('report_words', python, args : files('report_words.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 180, depends : [tools['railreport'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch'], tools['railsynth'],
    tools['railstore']])
test('report_hostile_values', python,
  args : files('report_hostile_values.py'), env : report_env,
  protocol : 'tap', suite : ['scipy', 'report'], timeout : 180,
  depends : [tools['railreport'], tools['railwelch'], tools['railpeaks'],
    tools['railmatch'], tools['railsynth']])
test('report_same_recording', python,
  args : files('report_same_recording.py'), env : report_env,
  protocol : 'tap', suite : ['scipy', 'report'], timeout : 180,
  depends : [tools['railreport'], tools['railwelch'], tools['railpeaks'],
    tools['railmatch'], tools['railfit'], tools['railsynth']])
test('report_same_figure', python, args : files('report_same_figure.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 300, depends : [tools['railreport'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch'], tools['railfit'],
    tools['railplot']])
test('report_fit_notes', python, args : files('report_fit_notes.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 180, depends : [tools['railreport'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch'], tools['railsynth']])
test('report_labels', python, args : files('report_labels.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 180, depends : [tools['railreport'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch'], tools['railsynth']])
test('report_many', python, args : files('report_many.py'),
  env : report_env, protocol : 'tap', suite : ['scipy', 'report'],
  timeout : 300, depends : [tools['railreport']])
test('report_wavelength_peaks', python,
  args : files('report_wavelength_peaks.py'), env : report_env,
  protocol : 'tap', suite : ['scipy', 'report', 'plot'], timeout : 300,
  depends : [tools['railreport'], tools['railstore'], tools['railwelch'],
    tools['railpeaks'], tools['railmatch'], tools['railsynth'],
    tools['railplot']])
