# lib/store: the HDF5 survey store (rail-store(5)) and record names on
# disk.  Sees core.
rail_store_src = files('store.c', 'store_base.c', 'store_attr.c',
  'store_rec.c', 'store_index.c', 'store_read.c', 'store_merge.c',
  'store_queue.c', 'store_sync.c', 'store_walk.c', 'store_check.c',
  'recname.c', 'srcname.c')
rail_store_part = static_library('rail_store', rail_store_src,
  include_directories : [rail_layer_inc['store'], rail_layer_inc['core'],
    config_inc],
  dependencies : [m_dep, hdf5_dep], pic : true)
