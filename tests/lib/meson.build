# librail as others see it: installed (meson install into a temporary
# DESTDIR), built against with pkg-config, exporting rail_ names only.
lib_env = test_env
lib_env.set('RAIL_MESON', find_program('meson').full_path())
lib_env.set('RAIL_PKG_CONFIG', find_program('pkg-config', 'pkgconf').full_path())
lib_env.set('RAIL_CC', cc.cmd_array()[0])
lib_env.set('RAIL_SANITIZE', get_option('b_sanitize'))
test('lib_install', python, args : files('install.py'),
  depends : [rail_lib.get_shared_lib(), rail_lib.get_static_lib()],
  env : lib_env, protocol : 'tap', suite : ['cli', 'lib'], timeout : 300,
  is_parallel : false)
test('lib_unused', python, args : files('unused.py'),
  env : test_env, protocol : 'tap', suite : ['cli', 'lib'])
test('source_rules', python, args : files('source_rules.py'),
  env : test_env, protocol : 'tap', suite : ['cli', 'lib'])
test('lib_exports', python, args : [files('exports.py'),
    rail_lib.get_shared_lib(), rail_lib.get_static_lib(), rail_public_headers],
  env : lib_env, protocol : 'tap', suite : ['cli', 'lib'])
test('programs', python, args : files('programs.py'),
  env : test_env, protocol : 'tap', suite : ['cli', 'lib'])
# No function over 150 lines in lib/ or tools/ but those longest.allow lets
# off while their branches shorten them (issue 24).
test('longest_check', python, args : files('longest_check.py'),
  env : test_env, protocol : 'tap', suite : ['cli', 'lib'])
tool_links_env = lib_env
tool_links_env.set('RAIL_HDF5_STATIC',
  get_option('hdf5_static').disabled() ? 'disabled' : 'auto')
tool_links_env.set('RAIL_MATH_STATIC',
  get_option('math_static').disabled() ? 'disabled' : 'auto')
test('tool_links', python, args : files('tool_links.py'),
  depends : [tools['railwelch'], tools['railpeaks'], tools['railmatch'],
    tools['railfit'], tools['railmodel'], tools['railsynth'],
    tools['railplot'], tools['railstore'], tools['railreport']],
  env : tool_links_env, protocol : 'tap', suite : ['cli', 'lib'])
