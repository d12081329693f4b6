# Sourced by each example's run.sh: the repository root as working directory, Open MPI allowed
# to run as root and on more ranks than cores, and the Python that has matplotlib and h5py.
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3
