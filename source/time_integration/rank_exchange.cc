#include <ldemfem/time_integration/rank_exchange.h>

#include <algorithm>
#include <tuple>

namespace ldemfem
{
  namespace time_integration
  {
    void
    RankExchange::set_communicator(const MPI_Comm c)
    {
      int size = 1, rank = 0;
      MPI_Comm_size(c, &size);
      MPI_Comm_rank(c, &rank);
      comm    = size > 1 ? c : MPI_COMM_NULL;
      n_procs = size;
      my_rank = rank;
    }

    void
    RankExchange::set_single_rank()
    {
      comm    = MPI_COMM_NULL;
      n_procs = 1;
      my_rank = 0;
    }

    void
    RankExchange::assign_blocks(const NodePartition &partition)
    {
      std::tie(my_first_block, my_end_block)
        = partition.rank_blocks(my_rank, n_procs);
      exchanges.clear();
      if (n_procs == 1)
        return;
      const auto in_rank = [&](const std::size_t c, const int r)
      {
        const auto [c0, c1] = partition.rank_chunks(r, n_procs);
        return c >= c0 && c < c1;
      };
      const std::vector<std::size_t> mine
        = partition.ghost_chunks(my_rank, n_procs);
      for (int peer = 0; peer < n_procs; ++peer)
      {
        if (peer == my_rank)
          continue;
        Exchange e;
        e.peer = peer;
        for (const std::size_t c : partition.ghost_chunks(peer, n_procs))
          if (in_rank(c, my_rank))
            e.send_chunks.push_back(c);
        for (const std::size_t c : mine)
          if (in_rank(c, peer))
            e.receive_chunks.push_back(c);
        if (!e.send_chunks.empty() || !e.receive_chunks.empty())
          exchanges.push_back(std::move(e));
      }
    }

    void
    RankExchange::exchange_positions(const NodePartition &partition,
                                     const std::size_t    n_nodes,
                                     std::vector<double> &position)
    {
      const double      start       = MPI_Wtime();
      const std::size_t chunk_nodes = partition.chunk_nodes;
      const auto        range       = [&](const std::size_t c)
      {
        return std::make_pair(3 * c * chunk_nodes,
                              3 * std::min(n_nodes, (c + 1) * chunk_nodes));
      };
      std::vector<MPI_Request> requests;
      requests.reserve(2 * exchanges.size());
      for (Exchange &e : exchanges)
      {
        std::size_t n = 0;
        for (const std::size_t c : e.receive_chunks)
          n += range(c).second - range(c).first;
        e.receive_buffer.resize(n);
        requests.emplace_back();
        MPI_Irecv(e.receive_buffer.data(),
                  static_cast<int>(n),
                  MPI_DOUBLE,
                  e.peer,
                  0,
                  comm,
                  &requests.back());
      }
      for (Exchange &e : exchanges)
      {
        e.send_buffer.clear();
        for (const std::size_t c : e.send_chunks)
        {
          const auto [q0, q1] = range(c);
          e.send_buffer.insert(e.send_buffer.end(),
                               position.begin() + q0,
                               position.begin() + q1);
        }
        requests.emplace_back();
        MPI_Isend(e.send_buffer.data(),
                  static_cast<int>(e.send_buffer.size()),
                  MPI_DOUBLE,
                  e.peer,
                  0,
                  comm,
                  &requests.back());
      }
      MPI_Waitall(static_cast<int>(requests.size()),
                  requests.data(),
                  MPI_STATUSES_IGNORE);
      for (const Exchange &e : exchanges)
      {
        std::size_t k = 0;
        for (const std::size_t c : e.receive_chunks)
        {
          const auto [q0, q1] = range(c);
          std::copy(e.receive_buffer.begin() + k,
                    e.receive_buffer.begin() + k + (q1 - q0),
                    position.begin() + q0);
          k += q1 - q0;
        }
      }
      mpi_seconds += MPI_Wtime() - start;
    }

    void
    RankExchange::sum_over_blocks(std::vector<double> &partial,
                                  const unsigned int   width,
                                  const std::size_t    n_blocks,
                                  double              *total) const
    {
      // Only one rank has a non-zero entry in each place, so the sum over
      // the ranks is exact, whatever order MPI adds them in.
      if (n_procs > 1)
      {
        const double start = MPI_Wtime();
        MPI_Allreduce(MPI_IN_PLACE,
                      partial.data(),
                      static_cast<int>(partial.size()),
                      MPI_DOUBLE,
                      MPI_SUM,
                      comm);
        mpi_seconds += MPI_Wtime() - start;
      }
      for (unsigned int w = 0; w < width; ++w)
        total[w] = 0.0;
      for (std::size_t B = 0; B < n_blocks; ++B)
        for (unsigned int w = 0; w < width; ++w)
          total[w] += partial[width * B + w];
    }

    void
    RankExchange::add_over_ranks(std::vector<double> &terms) const
    {
      MPI_Allreduce(MPI_IN_PLACE,
                    terms.data(),
                    static_cast<int>(terms.size()),
                    MPI_DOUBLE,
                    MPI_SUM,
                    comm);
    }

    void
    RankExchange::gather(const NodePartition                      &partition,
                         const std::size_t                         n_nodes,
                         const std::vector<std::vector<double> *> &node_arrays,
                         std::vector<double> &bar_array) const
    {
      const std::size_t chunk_nodes = partition.chunk_nodes;
      std::vector<int>  node_count(n_procs), node_first(n_procs),
        bar_count(n_procs), bar_first(n_procs);
      for (int r = 0; r < n_procs; ++r)
      {
        const auto [c0, c1]  = partition.rank_chunks(r, n_procs);
        const std::size_t n0 = std::min(n_nodes, c0 * chunk_nodes);
        const std::size_t n1 = std::min(n_nodes, c1 * chunk_nodes);
        node_first[r]        = static_cast<int>(3 * n0);
        node_count[r]        = static_cast<int>(3 * (n1 - n0));
        bar_first[r]         = static_cast<int>(partition.chunk_bar_start[c0]);
        bar_count[r]         = static_cast<int>(partition.chunk_bar_start[c1]
                                        - partition.chunk_bar_start[c0]);
      }
      for (std::vector<double> *array : node_arrays)
        MPI_Allgatherv(MPI_IN_PLACE,
                       0,
                       MPI_DATATYPE_NULL,
                       array->data(),
                       node_count.data(),
                       node_first.data(),
                       MPI_DOUBLE,
                       comm);
      MPI_Allgatherv(MPI_IN_PLACE,
                     0,
                     MPI_DATATYPE_NULL,
                     bar_array.data(),
                     bar_count.data(),
                     bar_first.data(),
                     MPI_DOUBLE,
                     comm);
    }
  } // namespace time_integration
} // namespace ldemfem
