#include <mpmcd/base/utilities.h>
#include <mpmcd/contact/contact_compliance.h>

#include <algorithm>

namespace mpmcd
{
  template <int dim>
  void
  ContactCompliance<dim>::reinit(const unsigned int m, const unsigned int n)
  {
    Assert(m % dim == 0 && n % dim == 0, ExcInternalError());
    n_rows = m;
    columns.assign(n / dim, Column());
  }



  template <int dim>
  unsigned int
  ContactCompliance<dim>::m() const
  {
    return n_rows;
  }



  template <int dim>
  unsigned int
  ContactCompliance<dim>::n() const
  {
    return dim * columns.size();
  }



  namespace
  {
    /**
     * The first block of @p column whose row contact is not below @p c2.
     */
    template <typename Iterator>
    Iterator
    find_row(Iterator begin, Iterator end, const unsigned int c2)
    {
      return std::lower_bound(begin,
                              end,
                              c2,
                              [](const auto &entry, const unsigned int c) {
                                return entry.first < c;
                              });
    }



    /**
     * Give @p column a block, zero where it has none, for the row contact
     * row_of(*i) of every i in [first, last), sorted by it (a contact may
     * repeat); @p merged is scratch.
     */
    template <typename Column, typename Iterator, typename RowOf>
    void
    make_room(Column        &column,
              Iterator       first,
              const Iterator last,
              const RowOf   &row_of,
              Column        &merged)
    {
      merged.clear();
      merged.reserve(column.size() + (last - first));
      auto it = column.begin();
      for (; first != last; ++first)
        {
          const unsigned int c2 = row_of(*first);
          if (!merged.empty() && merged.back().first == c2)
            continue;
          for (; it != column.end() && it->first < c2; ++it)
            merged.push_back(*it);
          if (it != column.end() && it->first == c2)
            merged.push_back(*it++);
          else
            merged.emplace_back(c2, typename Column::value_type::second_type{});
        }
      merged.insert(merged.end(), it, column.end());
      column.swap(merged);
    }
  } // namespace



  template <int dim>
  const typename ContactCompliance<dim>::Block *
  ContactCompliance<dim>::block(const unsigned int c2,
                                const unsigned int c) const
  {
    AssertIndexRange(c, columns.size());
    const auto it = find_row(columns[c].begin(), columns[c].end(), c2);
    return it == columns[c].end() || it->first != c2 ? nullptr : &it->second;
  }



  template <int dim>
  double
  ContactCompliance<dim>::operator()(const unsigned int i,
                                     const unsigned int j) const
  {
    AssertIndexRange(i, n_rows);
    const Block *b = block(i / dim, j / dim);
    return b == nullptr ? 0. : (*b)[dim * (i % dim) + j % dim];
  }



  template <int dim>
  double &
  ContactCompliance<dim>::operator()(const unsigned int i, const unsigned int j)
  {
    AssertIndexRange(i, n_rows);
    AssertIndexRange(j / dim, columns.size());
    Column    &column = columns[j / dim];
    const auto it     = find_row(column.begin(), column.end(), i / dim);
    if (it != column.end() && it->first == i / dim)
      return it->second[dim * (i % dim) + j % dim];
    return column.emplace(it, i / dim, Block{})
      ->second[dim * (i % dim) + j % dim];
  }



  template <int dim>
  void
  ContactCompliance<dim>::add_to_column(
    Column                          &column,
    const std::vector<unsigned int> &row_contacts,
    const std::vector<Direction>    &row_directions,
    const unsigned int               r,
    const double                    *values,
    const unsigned int               n,
    const bool                       have_rows,
    const double                     factor,
    Column                          &merged)
  {
    if (!have_rows)
      make_room(
        column,
        row_contacts.begin(),
        row_contacts.end(),
        [](const unsigned int c2) { return c2; },
        merged);
    auto it = column.begin();
    for (unsigned int i = 0; i < row_directions.size(); ++i)
      {
        const auto [c2, r2] = row_directions[i];
        while (it->first < c2)
          ++it;
        it->second[dim * r2 + r] += factor * values[i * n];
      }
  }



  template <int dim>
  void
  ContactCompliance<dim>::add(
    const std::vector<std::vector<Direction>> &rows,
    const std::vector<std::vector<Direction>> &columns_of,
    const double                              *values,
    const double                               factor)
  {
    Assert(rows.size() == columns_of.size(), ExcInternalError());
    const unsigned int nb = rows.size();
    // Per body its row contacts and the start of its block; per column
    // contact the bodies' columns that go into it, in the order of the
    // bodies.
    std::vector<std::vector<unsigned int>> row_contacts(nb);
    std::vector<std::size_t>               offset(nb + 1, 0);
    std::vector<std::vector<std::pair<unsigned int, unsigned int>>> into(
      columns.size());
    for (unsigned int b = 0; b < nb; ++b)
      {
        Assert(std::is_sorted(rows[b].begin(), rows[b].end()),
               ExcInternalError());
        Assert(std::is_sorted(columns_of[b].begin(), columns_of[b].end()),
               ExcInternalError());
        offset[b + 1] = offset[b] + rows[b].size() * columns_of[b].size();
        if (columns_of[b].empty())
          continue;
        for (const auto &[c, r] : rows[b])
          if (row_contacts[b].empty() || row_contacts[b].back() != c)
            row_contacts[b].push_back(c);
        for (unsigned int j = 0; j < columns_of[b].size(); ++j)
          {
            AssertIndexRange(columns_of[b][j].first, columns.size());
            into[columns_of[b][j].first].emplace_back(b, j);
          }
      }
    for_each_index(columns.size(), [&](const unsigned int c) {
      Column merged;
      for (unsigned int k = 0; k < into[c].size(); ++k)
        {
          const auto [b, j] = into[c][k];
          add_to_column(columns[c],
                        row_contacts[b],
                        rows[b],
                        columns_of[b][j].second,
                        values + offset[b] + j,
                        columns_of[b].size(),
                        k > 0 && into[c][k - 1].first == b,
                        factor,
                        merged);
        }
    });
  }



  template <int dim>
  void
  ContactCompliance<dim>::add_terms(std::vector<Term> &terms)
  {
    std::stable_sort(terms.begin(),
                     terms.end(),
                     [](const Term &a, const Term &b) {
                       return a.column < b.column ||
                              (a.column == b.column && a.row < b.row);
                     });
    Column merged;
    for (auto t = terms.begin(); t != terms.end();)
      {
        AssertIndexRange(t->column, columns.size());
        Column &column = columns[t->column];
        auto    end    = t;
        while (end != terms.end() && end->column == t->column)
          ++end;
        make_room(
          column, t, end, [](const Term &term) { return term.row; }, merged);
        auto it = column.begin();
        for (; t != end; ++t)
          {
            while (it->first < t->row)
              ++it;
            it->second[t->entry] += t->value;
          }
      }
  }



  template <int dim>
  void
  ContactCompliance<dim>::vmult_add(Vector<double>       &v,
                                    const Vector<double> &f) const
  {
    for (unsigned int c = 0; c < columns.size(); ++c)
      for (const auto &[c2, block] : columns[c])
        for (unsigned int r2 = 0; r2 < dim; ++r2)
          v[dim * c2 + r2] +=
            internal::block_row_times<dim>(block, r2, f.begin() + dim * c);
  }



  template <int dim>
  void
  ContactCompliance<dim>::vmult_add_normal(Vector<double>       &v,
                                           const Vector<double> &f) const
  {
    for (unsigned int c = 0; c < columns.size(); ++c)
      if (internal::has_force<dim>(f.begin() + dim * c))
        for (const auto &[c2, block] : columns[c])
          v[dim * c2] +=
            internal::block_row_times<dim>(block, 0, f.begin() + dim * c);
  }



  template <int dim>
  void
  ContactCompliance<dim>::copy_from(const FullMatrix<double> &G)
  {
    reinit(G.m(), G.n());
    for (unsigned int i = 0; i < G.m(); ++i)
      for (unsigned int j = 0; j < G.n(); ++j)
        if (G(i, j) != 0)
          (*this)(i, j) = G(i, j);
  }



  template <int dim>
  const typename ContactCompliance<dim>::Column &
  ContactCompliance<dim>::column(const unsigned int c) const
  {
    AssertIndexRange(c, columns.size());
    return columns[c];
  }



  template <int dim>
  std::size_t
  ContactCompliance<dim>::n_blocks() const
  {
    std::size_t n = 0;
    for (const auto &column : columns)
      n += column.size();
    return n;
  }



  template class ContactCompliance<2>;
  template class ContactCompliance<3>;
} // namespace mpmcd
