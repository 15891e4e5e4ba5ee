#ifndef mpmcd_contact_contact_compliance_h
#define mpmcd_contact_contact_compliance_h

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <utility>
#include <vector>

namespace mpmcd
{
  using namespace dealii;

  /**
   * The compliance G of the contact problem, stored by dim x dim blocks of
   * pairs of contacts (a contact has dim directions: its normal and dim - 1
   * tangents): two contacts couple only where they act on the same body, so
   * that the storage and a Gauss-Seidel sweep cost what the couplings do,
   * not the square of the number of contacts.
   */
  template <int dim>
  class ContactCompliance
  {
  public:
    /** Directions per contact: the normal and dim - 1 tangents. */
    static constexpr unsigned int n_directions = dim;

    /** One block: G(dim c2 + r2, dim c + r) at [dim r2 + r]. */
    using Block = std::array<double, dim * dim>;

    /**
     * One column of blocks: for each coupled contact c2, in increasing
     * order, the block G(dim c2 + ., dim c + .).
     */
    using Column = std::vector<std::pair<unsigned int, Block>>;

    /**
     * Make an empty (zero) m x n compliance; m = n = dim n_contacts.
     */
    void
    reinit(const unsigned int m, const unsigned int n);

    /**
     * Number of rows.
     */
    unsigned int
    m() const;

    /**
     * Number of columns.
     */
    unsigned int
    n() const;

    /**
     * Entry (i, j); zero where no block is stored.
     */
    double
    operator()(const unsigned int i, const unsigned int j) const;

    /**
     * Writable entry (i, j); creates its block.
     */
    double &
    operator()(const unsigned int i, const unsigned int j);

    /**
     * A direction (c, r) of a contact: c the contact, r = 0 its normal, 1
     * (and 2 in 3D) its tangents.
     */
    using Direction = std::pair<unsigned int, unsigned int>;

    /**
     * Add @p factor times the dense blocks of the bodies, one after another
     * in @p values: for body b, entry (i, j) of its rows[b].size() x
     * columns[b].size() row-major block belongs to row dim c_i + r_i, (c_i,
     * r_i) = @p rows[b][i], and column dim c_j + r_j, (c_j, r_j) =
     * @p columns[b][j]; both sorted by (c, r). Only the columns named get
     * blocks. The columns are filled on threads, each from the bodies in
     * their order: the same sums as one body after another.
     */
    void
    add(const std::vector<std::vector<Direction>> &rows,
        const std::vector<std::vector<Direction>> &columns,
        const double                              *values,
        const double                               factor);

    /**
     * One term of an entry of G, for add_terms(): G(dim row + r, dim
     * column + s) += value, with entry = dim r + s.
     */
    struct Term
    {
      /** The contact of the column. */
      unsigned int column;
      /** The contact of the row. */
      unsigned int row;
      /** dim r + s, the entry within the block. */
      unsigned int entry;
      /** The value added. */
      double value;
    };

    /**
     * Add every term of @p terms (which it sorts): the same sums as
     * operator()(i, j) += value term after term, the terms of one entry in
     * the order of the list, at the cost of one sort instead of a search
     * and an insertion per term.
     */
    void
    add_terms(std::vector<Term> &terms);

    /**
     * The block G(dim c2 + ., dim c + .) of column @p c, or nullptr where
     * none is stored.
     */
    const Block *
    block(const unsigned int c2, const unsigned int c) const;

    /**
     * v += G f.
     */
    void
    vmult_add(Vector<double> &v, const Vector<double> &f) const;

    /**
     * The normal rows of v += G f: v(dim c) for every contact c, the same
     * bits as vmult_add() there; the tangential rows of @p v are left as
     * they are, and the columns of contacts without force are skipped.
     */
    void
    vmult_add_normal(Vector<double> &v, const Vector<double> &f) const;

    /**
     * Set from a dense matrix (for tests), storing the nonzero blocks.
     */
    void
    copy_from(const FullMatrix<double> &G);

    /**
     * The blocks of the column of contact @p c.
     */
    const Column &
    column(const unsigned int c) const;

    /**
     * Number of stored blocks.
     */
    std::size_t
    n_blocks() const;

  private:
    /** See m(). */
    unsigned int n_rows = 0;
    /** Per contact, its column of blocks. */
    std::vector<Column> columns;

    /**
     * Add one column of a body's block, direction @p r of the contact whose
     * column is @p column: its entry for row i is values[i n] (@p values
     * points at the column's first entry of the row-major block with @p n
     * columns), row i being @p row_directions[i], whose contacts in order
     * are @p row_contacts. First a zero block for each row contact the
     * column does not have yet, unless @p have_rows, then the values;
     * @p merged is scratch.
     */
    static void
    add_to_column(Column                          &column,
                  const std::vector<unsigned int> &row_contacts,
                  const std::vector<Direction>    &row_directions,
                  const unsigned int               r,
                  const double                    *values,
                  const unsigned int               n,
                  const bool                       have_rows,
                  const double                     factor,
                  Column                          &merged);
  };



  namespace internal
  {
    /**
     * Row @p r2 of @p block times the force of one contact at @p f: the sum
     * over its directions in their order.
     */
    template <int dim>
    inline double
    block_row_times(const std::array<double, dim * dim> &block,
                    const unsigned int                   r2,
                    const double                        *f)
    {
      double sum = block[dim * r2] * f[0];
      for (unsigned int r = 1; r < dim; ++r)
        sum += block[dim * r2 + r] * f[r];
      return sum;
    }



    /**
     * Whether any direction of the force of one contact at @p f is nonzero.
     */
    template <int dim>
    inline bool
    has_force(const double *f)
    {
      for (unsigned int r = 0; r < dim; ++r)
        if (f[r] != 0)
          return true;
      return false;
    }
  } // namespace internal
} // namespace mpmcd

#endif
