# Parameter files (Tables 1 and 2 of the reference paper, FRA classes, axle
# layouts) and the demo survey are installed for the tools to find.
data_files = []
foreach f : ['track-viaduct.params', 'vehicle-metro.params', 'fra.params',
             'train-metro3.params']
  if fs.exists(f)
    data_files += f
  endif
endforeach
install_data(data_files, install_dir : get_option('datadir') / 'railtools')
