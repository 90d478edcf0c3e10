/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
  SPDX-License-Identifier: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::steadyExtrapolation

Description
    Extrapolation of a steady (pseudo-time) iteration to its fixed point
    along its slowest mode: PIMPLE { extrapolation { ... } } in
    system/fvSolution, steady iterations (ddt(U) steadyState) only.

    A fixed-point iteration whose error is dominated by one slowly decaying
    mode changes by d, r d, r^2 d, ... from one snapshot to the next (every
    `interval` iterations), and what is still to come is d r/(1 - r).  Every
    `interval` iterations the change d_k of U and theta (if the law has it)
    since the last snapshot is compared with the one before:
    r = <d_k, d_k-1>/<d_k-1, d_k-1> (volume-weighted) per field.  When the
    two changes are parallel in U and in theta (cosine above
    `collinearity`; p_rgh, whose changes also hold those of its loosely
    converged solves, moves with them but is not compared),
    the fields' r agree with each other and with the previous snapshot's
    within `ratioTolerance`, and minRatio < r < 1, U, p_rgh, theta and the
    face flux phi are moved on by d_k min(r/(1 - r), maxFactor), with theta
    kept above half its value (a jump that this would cut below one times
    d_k is not taken).  The iteration then goes on from there; a jump does
    not change its fixed point, only how soon it is reached.  Jumps are at
    least `spacing` snapshots apart, so that the steady criterion, which
    settles for a few checks after each, can see the iteration between
    them; there are at most `maxJumps`.  A frozen theta (solveTheta false)
    does not change, so nothing is extrapolated then.

    The time index of the last jump is in the mesh's data dictionary
    (keyword steadyExtrapolation; -1 before the first), where
    granularSteadyState reads it: a check interval that contains a jump
    does not count as a change of the iteration.

    \verbatim
        PIMPLE
        {
            extrapolation
            {
                interval        20;     // iterations between snapshots
                maxFactor       30;     // largest step, in units of d_k
                minRatio        0.5;    // faster modes need no help
                collinearity    0.99;
                ratioTolerance  0.03;
                spacing         5;      // snapshots between jumps, >= 3
                maxJumps        10;
            }
        }
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef steadyExtrapolation_H
#define steadyExtrapolation_H

#include "fvCFD.H"

namespace Foam
{

class steadyExtrapolation
{
    // The snapshot of one field and its change since the one before
    template<class FieldType>
    struct history
    {
        FieldType& field;
        autoPtr<FieldType> last;
        autoPtr<FieldType> change;

        explicit history(FieldType& f) : field(f) {}

        void clear() { last.clear(); change.clear(); }
    };

    const fvMesh& mesh_;
    bool active_;
    label interval_;
    scalar maxFactor_;
    scalar minRatio_;
    scalar collinearity_;
    scalar ratioTolerance_;
    scalar lastRatio_;
    label spacing_;
    label maxJumps_;
    label nJumps_;
    label sinceJump_;

    history<volVectorField> U_;
    history<volScalarField> p_;
    autoPtr<history<volScalarField>> theta_;
    history<surfaceScalarField> phi_;

    // Volume-weighted inner product of the cell values
    template<class Type>
    static scalar dot
    (
        const GeometricField<Type, fvPatchField, volMesh>& a,
        const GeometricField<Type, fvPatchField, volMesh>& b
    )
    {
        const Field<Type> Va(a.mesh().V().field()*a.primitiveField());
        return gSumProd(Va, b.primitiveField());
    }

    template<class FieldType>
    static autoPtr<FieldType> copyOf(const FieldType& f, const word& what)
    {
        return autoPtr<FieldType>::New(f.name() + what, f);
    }

    // Ratio and cosine of the new change against the last; false if there
    // is no last change or it vanishes
    template<class Type>
    bool compare
    (
        history<GeometricField<Type, fvPatchField, volMesh>>& h,
        scalar& ratio,
        scalar& cosine
    )
    {
        typedef GeometricField<Type, fvPatchField, volMesh> FieldType;
        const FieldType d(h.field.name() + "Change", h.field - h.last());
        bool ok = false;
        if (h.change.valid())
        {
            const scalar dd0 = dot(d, h.change());
            const scalar d0d0 = dot(h.change(), h.change());
            const scalar dd = dot(d, d);
            if (d0d0 > VSMALL && dd > VSMALL)
            {
                ratio = dd0/d0d0;
                cosine = dd0/(Foam::sqrt(d0d0)*Foam::sqrt(dd));
                ok = true;
            }
        }
        h.change = copyOf(d, "Change0");
        return ok;
    }

    template<class FieldType>
    static void snapshot(history<FieldType>& h)
    {
        h.last = copyOf(h.field, "Last");
    }

    template<class FieldType>
    static void jump(history<FieldType>& h, const scalar factor)
    {
        h.field += factor*(h.field - h.last());
    }


    void snapshotAll()
    {
        snapshot(U_); snapshot(p_); snapshot(phi_);
        if (theta_.valid()) { snapshot(theta_()); }
    }


public:

    steadyExtrapolation
    (
        const fvMesh& mesh,
        const dictionary& pimpleDict,
        volVectorField& U,
        volScalarField& p_rgh,
        surfaceScalarField& phi,
        volScalarField* thetaPtr
    )
    :
        mesh_(mesh),
        active_(pimpleDict.found("extrapolation")),
        interval_(20),
        maxFactor_(30),
        minRatio_(0.5),
        collinearity_(0.99),
        ratioTolerance_(0.03),
        lastRatio_(-1),
        spacing_(5),
        maxJumps_(10),
        nJumps_(0),
        sinceJump_(labelMax),
        U_(U),
        p_(p_rgh),
        theta_(),
        phi_(phi)
    {
        if (!active_)
        {
            return;
        }
        const dictionary& dict = pimpleDict.subDict("extrapolation");
        interval_ = dict.lookupOrDefault<label>("interval", interval_);
        spacing_ = dict.lookupOrDefault<label>("spacing", spacing_);
        maxJumps_ = dict.lookupOrDefault<label>("maxJumps", maxJumps_);
        maxFactor_ = dict.lookupOrDefault<scalar>("maxFactor", maxFactor_);
        minRatio_ = dict.lookupOrDefault<scalar>("minRatio", minRatio_);
        collinearity_ =
            dict.lookupOrDefault<scalar>("collinearity", collinearity_);
        ratioTolerance_ =
            dict.lookupOrDefault<scalar>("ratioTolerance", ratioTolerance_);

        auto bad = [&](const word& key, const char* what)
        {
            FatalIOErrorInFunction(dict)
                << "Keyword " << key << " in " << dict.dictName()
                << " must be " << what << nl
                << "    in dictionary " << dict.name()
                << exit(FatalIOError);
        };
        if (interval_ < 2) { bad("interval", "an integer >= 2"); }
        if (spacing_ < 3) { bad("spacing", "an integer >= 3"); }
        if (maxJumps_ < 0) { bad("maxJumps", "an integer >= 0"); }
        if (!(maxFactor_ > 0)) { bad("maxFactor", "> 0"); }
        if (!(minRatio_ >= 0 && minRatio_ < 1)) { bad("minRatio", "in [0, 1)"); }
        if (!(collinearity_ > 0 && collinearity_ <= 1))
        {
            bad("collinearity", "in (0, 1]");
        }
        if (!(ratioTolerance_ > 0)) { bad("ratioTolerance", "> 0"); }

        const word ddtU(mesh.ddtScheme("ddt(" + U.name() + ')')[0].wordToken());
        if (ddtU != "steadyState")
        {
            FatalIOErrorInFunction(dict)
                << "PIMPLE extrapolation is for a steady iteration only"
                << " (ddt(U) steadyState), not " << ddtU << nl
                << "    in dictionary " << dict.name()
                << exit(FatalIOError);
        }
        if (thetaPtr)
        {
            theta_.reset(new history<volScalarField>(*thetaPtr));
        }
        // Known to granularSteadyState from the start (also after a
        // restart, whose state may be one just after a jump)
        const_cast<fvMesh&>(mesh).data::set("steadyExtrapolation", label(-1));
        Info<< "Steady iteration extrapolated along its slowest mode every "
            << interval_ << " iterations (maxFactor " << maxFactor_
            << ", at least " << spacing_ << " snapshots apart, at most "
            << maxJumps_ << " jumps)" << nl << endl;
    }

    //- After an iteration: a snapshot every interval iterations, and a
    //  jump when the last changes agree.  True if it jumped.
    bool correct()
    {
        if (!active_ || mesh_.time().timeIndex() % interval_ != 0)
        {
            return false;
        }

        if (sinceJump_ < labelMax) { ++sinceJump_; }

        if (!U_.last.valid())
        {
            snapshotAll();
            return false;
        }

        // Compare the new changes with the last ones, field by field
        scalar rMin = GREAT, rMax = -GREAT, cosMin = GREAT;
        bool ok = true;
        // U and theta carry the slow mode; p_rgh's changes also hold those
        // of its loosely converged solves, so it moves with them (from its
        // last snapshot) but is not compared
        auto take = [&](bool valid, scalar r, scalar c)
        {
            ok = ok && valid;
            if (valid)
            {
                rMin = min(rMin, r); rMax = max(rMax, r);
                cosMin = min(cosMin, c);
            }
        };
        scalar r = 0, c = 0;
        bool valid = compare(U_, r, c);
        take(valid, r, c);
        if (theta_.valid())
        {
            valid = compare(theta_(), r, c);
            take(valid, r, c);
        }

        const scalar ratio = 0.5*(rMin + rMax);
        const bool agree =
            ok
         && cosMin > collinearity_
         && rMax - rMin < ratioTolerance_
         && ratio > minRatio_ && ratio < 1
         && lastRatio_ > 0 && mag(ratio - lastRatio_) < ratioTolerance_
         && sinceJump_ >= spacing_ && nJumps_ < maxJumps_;

        if (ok)
        {
            Info<< "steadyExtrapolation: change ratio " << rMin << " to "
                << rMax << ", cosine >= " << cosMin;
        }
        lastRatio_ = ok ? ratio : -1;

        if (!agree)
        {
            if (ok) { Info<< endl; }
            snapshotAll();
            return false;
        }

        const scalar step = min(ratio/(1 - ratio), maxFactor_);
        scalar factor = step;
        if (theta_.valid())
        {
            // theta stays above half its value: the factor is cut if needed
            const scalarField& th = theta_().field.primitiveField();
            const scalarField& th0 = theta_().last().primitiveField();
            forAll(th, celli)
            {
                const scalar dth = th[celli] - th0[celli];
                if (dth < 0)
                {
                    factor = min(factor, 0.5*th[celli]/(-dth));
                }
            }
            reduce(factor, minOp<scalar>());
        }
        if (factor < min(step, scalar(1)))
        {
            Info<< "; not moved on (theta would fall below half its value)"
                << endl;
            snapshotAll();
            return false;
        }

        Info<< "; moved on by " << factor << " times the last change" << endl;

        jump(U_, factor); jump(p_, factor); jump(phi_, factor);
        if (theta_.valid()) { jump(theta_(), factor); }
        U_.field.correctBoundaryConditions();
        p_.field.correctBoundaryConditions();
        if (theta_.valid()) { theta_().field.correctBoundaryConditions(); }

        // The history starts again from here
        U_.clear(); p_.clear(); phi_.clear();
        if (theta_.valid()) { theta_().clear(); }
        lastRatio_ = -1;
        snapshotAll();
        ++nJumps_;
        sinceJump_ = 0;

        const_cast<fvMesh&>(mesh_).data::set
        (
            "steadyExtrapolation",
            mesh_.time().timeIndex()
        );
        return true;
    }
};

} // End namespace Foam

#endif

// ************************************************************************* //
