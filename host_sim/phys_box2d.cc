// phys_box2d.cc - phys.h over Box2D 2.4.1 (C++ API). Box2D is tuned for objects of 0.1..10 m,
// so the world runs in metres and this file converts at the boundary.
#include "phys.h"

#include <box2d/box2d.h>
#include <cmath>
#include <new>

// Box2D 2.4.1 times every step and every island with gettimeofday for b2World::GetProfile
// (about 40 calls per 1 ms step: 3 % of a whole 4-against-4 game, more than its contact
// solver). The simulator never reads the profile, so it defines b2Timer itself: the library
// calls its timer through the PLT (objdump: call ...b2Timer...@plt), and an executable's
// definition of a symbol takes precedence over a shared library's (ELF interposition). The
// physics is untouched: runs stay byte-identical; only GetProfile would read zeros.
b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }

namespace {

constexpr double kMm = 0.001; // metres per mm
enum BodyKind : uintptr_t { kWall = 1, kBall = 2, kRobot = 3 };

inline uintptr_t tag(BodyKind k, int index) { return (uintptr_t)k | ((uintptr_t)index << 8); }
inline BodyKind kind_of(const b2Body *b) { return (BodyKind)(const_cast<b2Body *>(b)->GetUserData().pointer & 0xff); }
inline int index_of(const b2Body *b) { return (int)(const_cast<b2Body *>(b)->GetUserData().pointer >> 8); }

struct Robot {
    b2Body *body = nullptr;
    phys_robot_params_t params{};
    double cmd_vx = 0, cmd_vy = 0, cmd_w = 0;
    phys_contacts_t contacts{};
};

} // namespace

struct phys : public b2ContactListener {
    b2World world{b2Vec2(0.0f, 0.0f)};
    b2Body *ball = nullptr;
    phys_ball_params_t ball_params{};
    Robot robots[PHYS_MAX_ROBOTS];
    int robot_count = 0;

    void BeginContact(b2Contact *c) override
    {
        b2Body *a = c->GetFixtureA()->GetBody();
        b2Body *b = c->GetFixtureB()->GetBody();
        count(a, b);
        count(b, a);
    }
    void count(const b2Body *self, const b2Body *other)
    {
        if (kind_of(self) != kRobot) {
            return;
        }
        phys_contacts_t &k = robots[index_of(self)].contacts;
        switch (kind_of(other)) {
        case kRobot: k.robot_contacts++; break;
        case kWall: k.wall_contacts++; break;
        case kBall: k.ball_contacts++; break;
        }
    }
};

extern "C" {

phys_t *phys_create(void)
{
    phys_t *p = new (std::nothrow) phys();
    if (p != nullptr) {
        p->world.SetContactListener(p);
    }
    return p;
}

void phys_destroy(phys_t *p) { delete p; }

bool phys_add_wall_loop(phys_t *p, const double *xy_mm, size_t n, double restitution)
{
    if (n < 3 || n > 64) {
        return false;
    }
    b2Vec2 v[64];
    for (size_t i = 0; i < n; i++) {
        v[i].Set((float)(xy_mm[2 * i] * kMm), (float)(xy_mm[2 * i + 1] * kMm));
    }
    b2BodyDef bd;
    bd.userData.pointer = tag(kWall, 0);
    b2Body *body = p->world.CreateBody(&bd);
    b2ChainShape chain;
    chain.CreateLoop(v, (int32)n);
    b2FixtureDef fd;
    fd.shape = &chain;
    fd.friction = 0.2f;
    fd.restitution = (float)restitution;
    fd.restitutionThreshold = 0.05f;
    body->CreateFixture(&fd);
    return true;
}

bool phys_set_ball(phys_t *p, const phys_ball_params_t *bp, double x_mm, double y_mm)
{
    if (p->ball != nullptr || bp->radius_mm <= 0 || bp->mass_kg <= 0) {
        return false;
    }
    p->ball_params = *bp;
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.bullet = true; // kicked at several m/s: continuous collision against thin walls
    bd.position.Set((float)(x_mm * kMm), (float)(y_mm * kMm));
    bd.angularDamping = 5.0f;
    bd.userData.pointer = tag(kBall, 0);
    p->ball = p->world.CreateBody(&bd);
    b2CircleShape c;
    c.m_radius = (float)(bp->radius_mm * kMm);
    b2FixtureDef fd;
    fd.shape = &c;
    const double area = M_PI * c.m_radius * c.m_radius;
    fd.density = (float)(bp->mass_kg / area);
    fd.restitution = (float)bp->restitution;
    fd.restitutionThreshold = 0.05f;
    fd.friction = (float)bp->friction;
    p->ball->CreateFixture(&fd);
    return true;
}

int phys_add_robot(phys_t *p, const phys_robot_params_t *rp, double x_mm, double y_mm,
                   double heading_rad)
{
    if (p->robot_count >= PHYS_MAX_ROBOTS || rp->mass_kg <= 0) {
        return -1;
    }
    int idx = p->robot_count++;
    Robot &r = p->robots[idx];
    r.params = *rp;
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position.Set((float)(x_mm * kMm), (float)(y_mm * kMm));
    bd.angle = (float)heading_rad;
    bd.userData.pointer = tag(kRobot, idx);
    r.body = p->world.CreateBody(&bd);
    b2PolygonShape box;
    box.SetAsBox((float)(rp->half_length_mm * kMm), (float)(rp->half_width_mm * kMm));
    b2CircleShape head;
    head.m_p.Set((float)(rp->head_x_mm * kMm), 0.0f);
    head.m_radius = (float)(rp->head_radius_mm * kMm);
    const double area = 4.0 * rp->half_length_mm * rp->half_width_mm * kMm * kMm;
    b2FixtureDef fd;
    fd.density = (float)(0.9 * rp->mass_kg / area);
    fd.friction = (float)rp->friction;
    fd.restitution = 0.0f;
    fd.shape = &box;
    r.body->CreateFixture(&fd);
    const double harea = M_PI * head.m_radius * head.m_radius;
    fd.density = (float)(0.1 * rp->mass_kg / harea);
    fd.shape = &head;
    r.body->CreateFixture(&fd);
    return idx;
}

void phys_robot_command(phys_t *p, int robot, double vx, double vy, double w)
{
    if (robot < 0 || robot >= p->robot_count) {
        return;
    }
    Robot &r = p->robots[robot];
    r.cmd_vx = vx;
    r.cmd_vy = vy;
    r.cmd_w = w;
}

void phys_step(phys_t *p, double dt)
{
    // Legs: each robot pushes its velocity towards the commanded one with at most the walk's
    // acceleration (an impulse per step), so a blocked robot keeps pushing with bounded force
    // and what it really does drifts away from what it commanded.
    for (int i = 0; i < p->robot_count; i++) {
        Robot &r = p->robots[i];
        b2Body *b = r.body;
        const double a = b->GetAngle();
        const double c = std::cos(a), s = std::sin(a);
        const double want_x = (c * r.cmd_vx - s * r.cmd_vy) * kMm;
        const double want_y = (s * r.cmd_vx + c * r.cmd_vy) * kMm;
        const b2Vec2 v = b->GetLinearVelocity();
        double dvx = want_x - v.x, dvy = want_y - v.y;
        const double dv = std::hypot(dvx, dvy);
        const double dv_max = r.params.max_accel_mm_s2 * kMm * dt;
        if (dv > dv_max) {
            dvx *= dv_max / dv;
            dvy *= dv_max / dv;
        }
        const float m = b->GetMass();
        b->ApplyLinearImpulseToCenter(b2Vec2((float)(m * dvx), (float)(m * dvy)), true);
        double dw = r.cmd_w - b->GetAngularVelocity();
        const double dw_max = r.params.max_alpha_rad_s2 * dt;
        dw = dw > dw_max ? dw_max : (dw < -dw_max ? -dw_max : dw);
        b->ApplyAngularImpulse((float)(b->GetInertia() * dw), true);
    }
    // Rolling resistance of the ball: a constant deceleration until it rests (carpet).
    if (p->ball != nullptr) {
        b2Vec2 v = p->ball->GetLinearVelocity();
        const double speed = std::hypot((double)v.x, (double)v.y);
        const double dec = p->ball_params.roll_decel_mm_s2 * kMm * dt;
        if (speed <= dec) {
            p->ball->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
        } else {
            const double k = (speed - dec) / speed;
            p->ball->SetLinearVelocity(b2Vec2((float)(v.x * k), (float)(v.y * k)));
        }
    }
    p->world.Step((float)dt, 8, 3);
}

static void pose_of(const b2Body *b, phys_pose_t *out)
{
    const b2Vec2 x = b->GetPosition();
    const b2Vec2 v = b->GetLinearVelocity();
    out->x_mm = x.x / kMm;
    out->y_mm = x.y / kMm;
    out->heading_rad = b->GetAngle();
    out->vx_mm_s = v.x / kMm;
    out->vy_mm_s = v.y / kMm;
    out->omega_rad_s = b->GetAngularVelocity();
}

void phys_robot_pose(const phys_t *p, int robot, phys_pose_t *out)
{
    if (robot >= 0 && robot < p->robot_count) {
        pose_of(p->robots[robot].body, out);
    }
}

void phys_ball_pose(const phys_t *p, phys_pose_t *out)
{
    if (p->ball != nullptr) {
        pose_of(p->ball, out);
    }
}

void phys_ball_set(phys_t *p, double x, double y, double vx, double vy)
{
    if (p->ball == nullptr) {
        return;
    }
    p->ball->SetTransform(b2Vec2((float)(x * kMm), (float)(y * kMm)), 0.0f);
    p->ball->SetLinearVelocity(b2Vec2((float)(vx * kMm), (float)(vy * kMm)));
    p->ball->SetAngularVelocity(0.0f);
    p->ball->SetAwake(true);
}

void phys_robot_set(phys_t *p, int robot, double x, double y, double heading)
{
    if (robot < 0 || robot >= p->robot_count) {
        return;
    }
    b2Body *b = p->robots[robot].body;
    b->SetTransform(b2Vec2((float)(x * kMm), (float)(y * kMm)), (float)heading);
    b->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    b->SetAngularVelocity(0.0f);
}

void phys_robot_contacts(const phys_t *p, int robot, phys_contacts_t *out)
{
    if (robot >= 0 && robot < p->robot_count) {
        *out = p->robots[robot].contacts;
    }
}

double phys_ball_stop_distance_mm(const phys_t *p, double v0, double dt)
{
    // phys_step lowers the speed by a*dt before Box2D integrates x += v*dt (semi-implicit
    // Euler), so step k moves (v0 - k*a*dt)*dt while that is positive: a finite sum.
    const double a = p->ball_params.roll_decel_mm_s2;
    if (v0 <= 0 || a <= 0 || dt <= 0) {
        return 0;
    }
    const double n = std::floor(v0 / (a * dt));
    return dt * (n * v0 - a * dt * n * (n + 1) / 2);
}

} // extern "C"
