welch_helper = executable('welch_helper', 'welch_helper.c',
  dependencies : [librail_dep])
test('welch_unit', executable('test_welch', 'test_welch.c',
    dependencies : [librail_dep], include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'welch'])
test('welch_recording', executable('test_recording', 'test_recording.c',
    dependencies : [librail_dep], include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'welch'])
test('welch_textread', executable('test_textread', 'test_textread.c',
    dependencies : [librail_dep], include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'welch'])
# rail_text_open when each of its allocations fails in turn (issue 24):
# the allocator wrapped at link time, which needs the static librail.
test('welch_text_oom', executable('test_text_oom', 'test_text_oom.c',
    dependencies : [librail_dep], include_directories : include_directories('..'),
    link_args : ['-Wl,--wrap=malloc', '-Wl,--wrap=calloc',
      '-Wl,--wrap=realloc', '-Wl,--wrap=strdup']),
  protocol : 'tap', suite : ['unit', 'welch'])
test('welch_psdblock', executable('test_psdblock', 'test_psdblock.c',
    dependencies : [librail_dep], include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'welch'])
test('welch_calib', executable('test_calib', 'test_calib.c',
    dependencies : [librail_dep], include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'welch'])
test('welch_source', executable('test_source', 'test_source.c',
    dependencies : [librail_dep], include_directories : include_directories('..')),
  protocol : 'tap', suite : ['unit', 'welch'])
foreach t : [['welch_scipy', 'scipy'], ['welch_windows', 'scipy'],
             ['welch_readers', 'cli'], ['welch_bad_input', 'cli'],
             ['welch_edge_cases', 'cli'], ['welch_timecol', 'cli'],
             ['welch_lossy', 'cli'], ['welch_units', 'cli'],
             ['welch_loggers', 'scipy'], ['welch_metafile', 'cli'],
             ['welch_stdin', 'cli'], ['welch_extremes', 'scipy'],
             ['welch_calibration', 'scipy'],
             ['welch_metafile_limits', 'cli'],
             ['welch_default_segment', 'scipy'],
             ['welch_metafile_match', 'cli'], ['welch_nfc', 'cli'],
             ['welch_text_exact', 'scipy'],
             ['welch_logger_exports', 'scipy'],
             ['welch_text_acceptance', 'cli'],
             ['welch_hostile_text', 'scipy']]
  test(t[0], python, args : files(t[0] + '.py'),
    depends : [welch_helper, tools['railwelch']], env : test_env,
    protocol : 'tap', suite : [t[1], 'welch'], timeout : 120)
endforeach
# Keys a user brings never collide with the tools' own (issue 26.2).
test('welch_ownkeys', python, args : files('welch_ownkeys.py'),
  depends : [tools['railwelch'], tools['railpeaks'], tools['railmatch'],
    tools['railfit'], tools['railstore'], tools['railsynth']],
  env : test_env,
  protocol : 'tap', suite : ['scipy', 'welch'], timeout : 300)
test('welch_passages', python, args : files('welch_passages.py'),
  depends : [tools['railwelch'], tools['railpeaks'], tools['railmatch']],
  env : test_env, protocol : 'tap', suite : ['scipy', 'welch'],
  timeout : 300)
