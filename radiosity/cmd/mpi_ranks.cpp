#include "radiosity/cmd/mpi_ranks.h"

#include <cstdlib>

#ifdef LCTS_HAVE_MPI
#include <mpi.h>
#endif

namespace radiosity::cmd {
namespace {

#ifdef LCTS_HAVE_MPI
class MpiRanks : public lcts::RowExchange {
  public:
    MpiRanks() {
        int ready = 0;
        MPI_Initialized(&ready);
        if (!ready) MPI_Init(nullptr, nullptr);
        MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
        MPI_Comm_size(MPI_COMM_WORLD, &m_size);
    }
    ~MpiRanks() override {
        int done = 0;
        MPI_Finalized(&done);
        if (!done) MPI_Finalize();
    }
    int rank() const override { return m_rank; }
    int size() const override { return m_size; }
    std::vector<double> all_gather(const std::vector<double>& mine) const override {
        const int count = static_cast<int>(mine.size());
        std::vector<int> counts(static_cast<std::size_t>(m_size)),
            offsets(static_cast<std::size_t>(m_size));
        MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
        int total = 0;
        for (int r = 0; r < m_size; ++r) {
            offsets[static_cast<std::size_t>(r)] = total;
            total += counts[static_cast<std::size_t>(r)];
        }
        std::vector<double> all(static_cast<std::size_t>(total));
        MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(),
                       offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD);
        return all;
    }

  private:
    int m_rank = 0, m_size = 1;
};

const MpiRanks* ranks_if_launched() {
    if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE")) return nullptr;
    static const MpiRanks ranks;
    return ranks.size() > 1 ? &ranks : nullptr;
}
#endif

}  // namespace

const lcts::RowExchange* mpi_ranks() {
#ifdef LCTS_HAVE_MPI
    return ranks_if_launched();
#else
    return nullptr;
#endif
}

int mpi_rank() {
    const lcts::RowExchange* r = mpi_ranks();
    return r ? r->rank() : 0;
}

}  // namespace radiosity::cmd
